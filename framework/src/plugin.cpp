#include <smx/plugin.h>

#include <algorithm>
#include <cstdlib>
#include <dirent.h>
#include <dlfcn.h>
#include <set>
#include <sstream>

namespace smx {

Registry& Registry::instance()
{
    static Registry registry;
    return registry;
}

void Registry::add(ComponentType type)
{
    type.manifest.library = loading_;
    std::string name = type.manifest.type;
    types_[name] = std::move(type);
}

const ComponentType* Registry::findType(const std::string& type) const
{
    auto it = types_.find(type);
    return it == types_.end() ? nullptr : &it->second;
}

const Manifest* Registry::find(const std::string& type) const
{
    const ComponentType* t = findType(type);
    return t ? &t->manifest : nullptr;
}

std::vector<std::string> Registry::types() const
{
    std::vector<std::string> out;
    for (const auto& [name, t] : types_) out.push_back(name);
    return out;
}

std::vector<std::string> pluginPath()
{
    std::vector<std::string> path;
    if (const char* env = std::getenv("SMX_PLUGIN_PATH")) {
        std::stringstream ss(env);
        std::string dir;
        while (std::getline(ss, dir, ':')) {
            if (!dir.empty()) path.push_back(dir);
        }
    }
    path.push_back(SMX_BUILD_PLUGIN_DIR);
    return path;
}

namespace {

std::vector<std::string> pluginFiles(const std::string& dir)
{
    std::vector<std::string> files;
    DIR* d = opendir(dir.c_str());
    if (!d) return files;
    while (dirent* e = readdir(d)) {
        std::string name = e->d_name;
        if (name.size() > 6 && name.rfind("lib", 0) == 0 && name.substr(name.size() - 3) == ".so") {
            files.push_back(dir + "/" + name);
        }
    }
    closedir(d);
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

std::vector<std::string> loadPluginFiles(const std::vector<std::string>& files)
{
    static std::set<std::string> loaded;
    std::vector<std::string> errors;
    Registry& registry = Registry::instance();
    for (const std::string& file : files) {
        if (!loaded.insert(file).second) continue;
        registry.setLoadingLibrary(file);
        if (!dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) errors.push_back(file + ": " + dlerror());
        registry.setLoadingLibrary("");
    }
    return errors;
}

std::vector<std::string> loadPlugins(const std::vector<std::string>& path)
{
    std::vector<std::string> files;
    for (const std::string& dir : path) {
        for (std::string& f : pluginFiles(dir)) files.push_back(std::move(f));
    }
    return loadPluginFiles(files);
}

}  // namespace smx
