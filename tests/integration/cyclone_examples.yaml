# Issue 25: a Cyclone DDS program (tests/cyclone/smx_cyclone_client.c, types from smx's IDL by
# Cyclone's idlc, Cyclone's own QoS) sees a running smx scenario: the ticker example's Payload at
# 100 Hz with no gap in header.seq, and every component's ComponentStatus on smx/monitor/status.
# (Before smx stopped sending Fast DDS 2.9's TypeInformation, Cyclone dropped every smx endpoint.)
name: cyclone_examples
timeout: 90
steps:
  - launch: {scenario: ../../scenarios/examples/ticker_relay.yaml}
  - wait: {components: all, state: connected}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", payload, --domain, "${domain}",
                --topic, /examples/relayed, --count, "300"]
      stdout: {contains: "300 of 300 on /examples/relayed from relay"}
      timeout: 40
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", status, --domain, "${domain}",
                --components, "ticker,relay,sink"]
      stdout: {matches: "status: relay: Relay connected.*in <- /examples/ticks \\(smx::msg::Payload"}
      timeout: 40
  # smx's own tools still see the topic with the type information gone.
  - run:
      command: [smx, topic, hz, /examples/relayed, --domain, "${domain}", --count, "2"]
      stdout: {contains: "0 dropped (0 total)"}
      timeout: 30
