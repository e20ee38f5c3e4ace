#include <smx/plugin.h>

#include <algorithm>
#include <cstdlib>
#include <dirent.h>
#include <dlfcn.h>
#include <elf.h>
#include <link.h>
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

void Registry::setBuildId(const std::string& library, const std::string& buildId)
{
    for (auto& [name, t] : types_) {
        if (t.manifest.library == library) t.manifest.buildId = buildId;
    }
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

// The GNU build id (the linker's hash of the file, NT_GNU_BUILD_ID) of a loaded object, in hex.
std::string gnuBuildId(const std::string& file)
{
    struct Search
    {
        const std::string* file;
        std::string id;
    } search{&file, {}};
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            auto* s = static_cast<Search*>(data);
            if (!info->dlpi_name || *s->file != info->dlpi_name) return 0;
            for (int k = 0; k < info->dlpi_phnum; ++k) {
                const ElfW(Phdr)& ph = info->dlpi_phdr[k];
                if (ph.p_type != PT_NOTE) continue;
                const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
                const char* end = p + ph.p_memsz;
                while (p + sizeof(ElfW(Nhdr)) <= end) {
                    const auto* n = reinterpret_cast<const ElfW(Nhdr)*>(p);
                    const char* name = p + sizeof(ElfW(Nhdr));
                    const char* desc = name + ((n->n_namesz + 3) & ~3u);
                    if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && std::string(name, 3) == "GNU") {
                        static const char* hex = "0123456789abcdef";
                        for (unsigned i = 0; i < n->n_descsz; ++i) {
                            const auto b = static_cast<unsigned char>(desc[i]);
                            s->id += hex[b >> 4];
                            s->id += hex[b & 15];
                        }
                        return 1;
                    }
                    p = desc + ((n->n_descsz + 3) & ~3u);
                }
            }
            return 1;
        },
        &search);
    return search.id;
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
        if (!dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) {
            errors.push_back(file + ": " + dlerror());
        } else {
            const std::string base = file.substr(file.find_last_of('/') + 1);
            const std::string id = gnuBuildId(file);
            registry.setBuildId(file, id.empty() ? base : base + "@" + id.substr(0, 16));
        }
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
