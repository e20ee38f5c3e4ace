// Component types: registered by plugins (shared libraries) found on the plugin path.
#pragma once

#include <smx/manifest.h>
#include <smx/scenario.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace smx {

class Component;

struct ComponentType
{
    Manifest manifest;
    std::function<std::unique_ptr<Component>()> create;
};

// All component types known to this process. Plugins add to it while they are dlopen'ed.
class Registry : public TypeCatalog
{
  public:
    static Registry& instance();

    void add(ComponentType type);
    const ComponentType* findType(const std::string& type) const;
    const Manifest* find(const std::string& type) const override;
    std::vector<std::string> types() const override;

    // The plugin file being loaded; registrations made meanwhile are attributed to it.
    void setLoadingLibrary(std::string path) { loading_ = std::move(path); }
    // Sets Manifest::buildId of the types that `library` registered.
    void setBuildId(const std::string& library, const std::string& buildId);

  private:
    std::map<std::string, ComponentType> types_;
    std::string loading_;
};

// The directories searched for plugins: $SMX_PLUGIN_PATH (':'-separated), then the build's plugin dir.
std::vector<std::string> pluginPath();

// dlopen's every lib*.so on the path once. Returns one message per plugin that failed to load.
std::vector<std::string> loadPlugins(const std::vector<std::string>& path = pluginPath());
// dlopen's the given plugin files (once each); a host loads only the libraries its scenario uses.
std::vector<std::string> loadPluginFiles(const std::vector<std::string>& files);

template <class T>
bool registerComponent(const char* typeName)
{
    ComponentType t;
    t.manifest.type = typeName;
    ManifestBuilder b(t.manifest);
    T::describe(b);
    t.create = [] { return std::unique_ptr<Component>(new T()); };
    Registry::instance().add(std::move(t));
    return true;
}

}  // namespace smx

#define SMX_CONCAT_INNER(a, b) a##b
#define SMX_CONCAT(a, b) SMX_CONCAT_INNER(a, b)
// In a plugin's .cpp: SMX_REGISTER_COMPONENT(MyClass, "MyType"). MyClass has
// `static void describe(smx::ManifestBuilder&)` and a default constructor.
#define SMX_REGISTER_COMPONENT(Class, TypeName)                                                 \
    namespace {                                                                                 \
    [[maybe_unused]] const bool SMX_CONCAT(smx_registered_, __LINE__) =                         \
        ::smx::registerComponent<Class>(TypeName);                                              \
    }
