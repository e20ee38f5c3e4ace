#include <smx/plugin.h>

#include <algorithm>
#include <cstdlib>
#include <dirent.h>
#include <filesystem>
#include <unistd.h>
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
    std::lock_guard<std::mutex> lock(mutex_);
    type.manifest.library = loading_;
    all_.push_back(std::move(type));
    const ComponentType* t = &all_.back();
    types_[t->manifest.type] = t;
    loadedNow_.push_back(t);
}

void Registry::setLoadingLibrary(std::string path)
{
    std::lock_guard<std::mutex> lock(mutex_);
    loading_ = std::move(path);
    if (!loading_.empty()) loadedNow_.clear();
}

std::vector<const ComponentType*> Registry::loadedNow() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return loadedNow_;
}

const ComponentType* Registry::findType(const std::string& type) const
{
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = types_.find(type);
    return it == types_.end() ? nullptr : it->second;
}

const Manifest* Registry::find(const std::string& type) const
{
    const ComponentType* t = findType(type);
    return t ? &t->manifest : nullptr;
}

void Registry::setBuildId(const std::string& library, const std::string& buildId, const std::string& reportedLibrary)
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (ComponentType& t : all_) {
        if (t.manifest.library != library) continue;
        t.manifest.buildId = buildId;
        if (!reportedLibrary.empty()) t.manifest.library = reportedLibrary;
    }
}

std::vector<std::string> Registry::types() const
{
    std::lock_guard<std::mutex> lock(mutex_);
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

namespace {

std::string buildIdOf(const std::string& loadedFile, const std::string& reportedFile)
{
    const std::string base = reportedFile.substr(reportedFile.find_last_of('/') + 1);
    const std::string id = gnuBuildId(loadedFile);
    return id.empty() ? base : base + "@" + id.substr(0, 16);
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
            registry.setBuildId(file, buildIdOf(file, file));
        }
        registry.setLoadingLibrary("");
    }
    return errors;
}

std::vector<const ComponentType*> loadPluginCopy(const std::string& library)
{
    static std::mutex mutex;
    static int counter = 0;
    std::lock_guard<std::mutex> lock(mutex);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(library, ec)) {
        throw std::runtime_error("plugin library '" + library + "' does not exist or is not a file");
    }
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path dir = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                      ("smx-swap-" + std::to_string(getpid()) + "-" + std::to_string(++counter));
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path copy = dir / std::filesystem::path(library).filename();
    if (ec || !std::filesystem::copy_file(library, copy, std::filesystem::copy_options::overwrite_existing, ec)) {
        throw std::runtime_error("cannot copy '" + library + "' to " + copy.string() + ": " + ec.message());
    }
    Registry& registry = Registry::instance();
    registry.setLoadingLibrary(copy.string());
    void* handle = dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL);
    const std::string error = handle ? "" : dlerror();
    std::vector<const ComponentType*> types = handle ? registry.loadedNow() : std::vector<const ComponentType*>{};
    if (handle) registry.setBuildId(copy.string(), buildIdOf(copy.string(), library), library);
    registry.setLoadingLibrary("");
    // The mapping stays; the copy's name is not needed any more.
    std::filesystem::remove_all(dir, ec);
    if (!handle) throw std::runtime_error("cannot load '" + library + "': " + error);
    if (types.empty()) throw std::runtime_error("'" + library + "' registers no component type");
    return types;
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
