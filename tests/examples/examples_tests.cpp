// The example components in an in-process host, fed and read over DDS by another participant.
#include "../support/plugin_run.h"

using smx::test::PluginRun;
using smx::test::take;

TEST_CASE("Relay republishes every Payload in order, stamp and data kept")
{
    PluginRun run(SMX_EXAMPLES_PLUGIN, "relay", "  - name: relay\n    type: Relay\n    process: p\n"
                                                "    inputs: {in: /ex/in}\n    outputs: {out: /ex/out}\n");
    auto* w = run.writer<smx::msg::Payload>("/ex/in");
    auto* r = run.reader<smx::msg::Payload>("/ex/out");
    run.connect("relay");
    // 30: within the side writer's and reader's KEEP_LAST depth of 32 (config/dds/smx_qos.xml smx_writer).
    for (int i = 1; i <= 30; ++i) {
        smx::msg::Payload m;
        m.header().stamp_ns(1000 + i);
        m.data(std::vector<uint8_t>(static_cast<size_t>(i), static_cast<uint8_t>(i)));
        REQUIRE(w->write(&m));
    }
    const auto got = take<smx::msg::Payload>(r, 30);
    REQUIRE(got.size() == 30);
    for (int i = 1; i <= 30; ++i) {
        INFO("message " << i);
        CHECK(got[i - 1].header().stamp_ns() == 1000 + i);
        CHECK(got[i - 1].data() == std::vector<uint8_t>(static_cast<size_t>(i), static_cast<uint8_t>(i)));
    }
}

TEST_CASE("Ticker publishes `count` Payloads of `payload_bytes`, stamps increasing, then stops")
{
    PluginRun run(SMX_EXAMPLES_PLUGIN, "ticker", "  - name: ticker\n    type: Ticker\n    process: p\n"
                                                 "    outputs: {out: /ex/tick}\n"
                                                 "    properties: {rate_hz: 200, count: 20, payload_bytes: 64, wait_for_subscribers: 1}\n");
    auto* r = run.reader<smx::msg::Payload>("/ex/tick");
    run.connect("ticker");
    const auto got = take<smx::msg::Payload>(r, 20);
    REQUIRE(got.size() == 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // 60 periods: a 21st would have come
    smx::msg::Payload extra;
    eprosima::fastdds::dds::SampleInfo info;
    CHECK(r->take_next_sample(&extra, &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    for (size_t i = 0; i < got.size(); ++i) {
        CHECK(got[i].data().size() == 64);
        if (i > 0) CHECK(got[i].header().stamp_ns() > got[i - 1].header().stamp_ns());
    }
}
