#pragma once

#include "core/Dictionary.h"
#include "core/EditDistance.h"
#include "core/Error.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace spindrift {

/// Run-time selection of a model by keyword (`type cubicSpline;`), as OpenFOAM's
/// run-time selection tables do, but filled explicitly by a `register...()` function per
/// module (SPlisHSPlasH's explicit list) instead of static-initialisation macros.
///
/// ```cpp
/// Registry<Kernel, Real> kernels;
/// kernels.add("cubicSpline", [](const Dictionary&, Real h) {
///     return std::make_unique<CubicSplineKernel>(h); });
/// auto k = kernels.create(schemes.subDict("kernel"), h);   // reads kernel/type
/// ```
/// An unknown name fails with
/// `file:line: kernel/type: unknown 'cubc'; valid: cubicSpline, wendlandC2 (did you mean
/// 'cubicSpline'?)`.
template <class Base, class... Args>
class Registry {
public:
    using Creator = std::function<std::unique_ptr<Base>(const Dictionary&, Args...)>;

    /// Registers `creator` under `name`; registering a name twice is a programming error.
    void add(std::string name, Creator creator) {
        if (name.empty() || !creator) {
            throw Error("Registry::add: empty name or creator");
        }
        if (!creators_.emplace(name, std::move(creator)).second) {
            throw Error("Registry::add: '" + name + "' is registered twice");
        }
    }

    bool contains(const std::string& name) const { return creators_.count(name) != 0; }

    /// Registered names, sorted.
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        out.reserve(creators_.size());
        for (const auto& [name, creator] : creators_) {
            out.push_back(name);
        }
        return out;
    }

    /// Creates the model named by `dict`'s `type` entry, passing it `dict` and `args`.
    std::unique_ptr<Base> create(const Dictionary& dict, Args... args) const {
        const std::string name = dict.get<std::string>("type");
        return make(name, dict, dict.location("type"), dict.scopedKey("type"),
                    std::forward<Args>(args)...);
    }

    /// Creates the model `name` (read from elsewhere, e.g. a keyword that is the model name
    /// itself), passing it `dict` and `args`; errors point at `dict`.
    std::unique_ptr<Base> createByName(const std::string& name,
                                       const Dictionary& dict,
                                       Args... args) const {
        return make(name, dict, dict.location(), dict.scope(), std::forward<Args>(args)...);
    }

private:
    std::unique_ptr<Base> make(const std::string& name,
                               const Dictionary& dict,
                               const SourceLocation& where,
                               const std::string& key,
                               Args... args) const {
        const auto it = creators_.find(name);
        if (it == creators_.end()) {
            throw Error::at(where, key, unknownNameMessage(name, names()));
        }
        return it->second(dict, std::forward<Args>(args)...);
    }

    std::map<std::string, Creator> creators_;
};

}  // namespace spindrift
