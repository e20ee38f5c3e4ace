// Component types: registered by plugins (shared libraries) found on the plugin path.
#pragma once

#include <smx/manifest.h>
#include <smx/scenario.h>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace smx {

class Component;

struct ComponentType
{
    Manifest manifest;
    std::function<std::unique_ptr<Component>()> create;
};

// All component types known to this process. Plugins add to it while they are dlopen'ed. A type
// loaded again (a hot swap loads a fresh copy of a library) becomes the current entry of its name;
// earlier versions stay valid, because running instances may still use them (nothing is unloaded).
class Registry : public TypeCatalog
{
  public:
    static Registry& instance();

    void add(ComponentType type);
    // The current (latest loaded) version of a type; nullptr when unknown.
    const ComponentType* findType(const std::string& type) const;
    const Manifest* find(const std::string& type) const override;
    std::vector<std::string> types() const override;

    // The plugin file being loaded; registrations made meanwhile are attributed to it.
    void setLoadingLibrary(std::string path);
    // Sets Manifest::buildId of the types that `library` registered, and renames their library
    // to `reportedLibrary` (a copy's original file) when it is given.
    void setBuildId(const std::string& library, const std::string& buildId, const std::string& reportedLibrary = {});
    // The types registered since the last setLoadingLibrary (the ones the library being loaded added).
    std::vector<const ComponentType*> loadedNow() const;

  private:
    mutable std::mutex mutex_;
    std::deque<ComponentType> all_;                     // every version, never moved
    std::map<std::string, const ComponentType*> types_; // name -> current version
    std::string loading_;
    std::vector<const ComponentType*> loadedNow_;
};

// The directories searched for plugins: $SMX_PLUGIN_PATH (':'-separated), then the build's plugin dir.
std::vector<std::string> pluginPath();

// dlopen's every lib*.so on the path once. Returns one message per plugin that failed to load.
std::vector<std::string> loadPlugins(const std::vector<std::string>& path = pluginPath());
// dlopen's the given plugin files (once each); a host loads only the libraries its scenario uses.
std::vector<std::string> loadPluginFiles(const std::vector<std::string>& files);

// Loads a fresh copy of the plugin file `library` (copied to a unique temporary name, dlopen'ed,
// then the copy removed), so that a library rebuilt at the same path really is new code: dlopen of
// an already loaded file returns the old one. Returns the types that copy registered, with
// Manifest::library = `library` and the copy's build id; throws std::runtime_error on failure.
std::vector<const ComponentType*> loadPluginCopy(const std::string& library);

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
