// A TypeCatalog of manifests declared in the test itself (no plugin loaded): each type added with the
// describe function a plugin's component would have.
#pragma once

#include <smx/manifest.h>
#include <smx/scenario.h>

#include <map>
#include <string>
#include <vector>

namespace smx::test {

class TypeTable : public TypeCatalog
{
  public:
    const Manifest* find(const std::string& type) const override
    {
        auto it = manifests_.find(type);
        return it == manifests_.end() ? nullptr : &it->second;
    }

    std::vector<std::string> types() const override
    {
        std::vector<std::string> out;
        for (const auto& [name, m] : manifests_)
            out.push_back(name);
        return out;
    }

  protected:
    void add(const std::string& type, void (*describe)(ManifestBuilder&))
    {
        Manifest& m = manifests_[type];
        m.type = type;
        ManifestBuilder b(m);
        describe(b);
    }

  private:
    std::map<std::string, Manifest> manifests_;
};

} // namespace smx::test
