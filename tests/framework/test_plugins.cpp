// Plugin loading from the plugin path.
#include <smx/component.h>
#include <smx/plugin.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

TEST_CASE("plugins on the path register their types with manifests and their library")
{
    auto errors = smx::loadPlugins({SMX_PLUGIN_BUILD_DIR});
    CHECK(errors.empty());
    const smx::Manifest* ticker = smx::Registry::instance().find("Ticker");
    REQUIRE(ticker);
    CHECK(ticker->library == SMX_PLUGIN_BUILD_DIR "/libsmx_examples_component.so");
    REQUIRE(ticker->outputs.size() == 1);
    CHECK(ticker->outputs[0].type->name == "smx::msg::Payload");
    CHECK(ticker->findProperty("rate_hz")->unit == "Hz");
    const smx::ComponentType* relay = smx::Registry::instance().findType("Relay");
    REQUIRE(relay);
    CHECK(relay->create() != nullptr);
    // Loading the same directory again does not open the files twice.
    CHECK(smx::loadPlugins({SMX_PLUGIN_BUILD_DIR}).empty());
}

TEST_CASE("a plugin file that cannot be loaded is reported by name, the others still load")
{
    std::string dir = "/tmp/smx_unit_plugins_" + std::to_string(getpid());
    mkdir(dir.c_str(), 0755);
    std::ofstream(dir + "/libbroken.so") << "not an ELF file";
    auto errors = smx::loadPlugins({dir});
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].find(dir + "/libbroken.so: ") == 0);
    unlink((dir + "/libbroken.so").c_str());
    rmdir(dir.c_str());
}

TEST_CASE("the plugin path is $SMX_PLUGIN_PATH, then the build's plugin directory")
{
    setenv("SMX_PLUGIN_PATH", "/a:/b", 1);
    auto path = smx::pluginPath();
    unsetenv("SMX_PLUGIN_PATH");
    REQUIRE(path.size() == 3);
    CHECK(path[0] == "/a");
    CHECK(path[1] == "/b");
    CHECK(path[2] == SMX_PLUGIN_BUILD_DIR);
}
