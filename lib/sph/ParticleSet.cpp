#include "sph/ParticleSet.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "sph/ParallelForAtLeast.h"

#include <algorithm>
#include <string>
#include <utility>

namespace spindrift::sph {

namespace {

const char* kindName(AttributeKind kind) {
    switch (kind) {
        case AttributeKind::scalar:
            return "scalar";
        case AttributeKind::vector:
            return "vector";
        case AttributeKind::label:
            return "label";
    }
    return "?";
}

}  // namespace

ParticleSet::ParticleSet(std::string name, Kind kind) : name_(std::move(name)), kind_(kind) {
    add("positions", AttributeKind::vector, true);
}

ParticleSet::ParticleSet(const ParticleSet& other) : name_(other.name_), kind_(other.kind_) {
    attributes_.reserve(other.attributes_.size());
    for (const auto& a : other.attributes_) {
        attributes_.push_back(std::make_unique<Attribute>(*a));
    }
}

ParticleSet& ParticleSet::operator=(const ParticleSet& other) {
    if (this != &other) {
        ParticleSet copy(other);
        *this = std::move(copy);
    }
    return *this;
}

void ParticleSet::resize(std::size_t n) {
    for (auto& a : attributes_) {
        switch (a->kind) {
            case AttributeKind::scalar:
                std::get<std::vector<Real>>(a->data).resize(n, a->scalarInitial);
                break;
            case AttributeKind::vector:
                std::get<VectorField>(a->data).resize(n, a->vectorInitial);
                break;
            case AttributeKind::label:
                std::get<std::vector<Index>>(a->data).resize(n, a->labelInitial);
                break;
        }
    }
}

ParticleSet::Attribute* ParticleSet::find(const std::string& name) {
    for (auto& a : attributes_) {
        if (a->name == name) {
            return a.get();
        }
    }
    return nullptr;
}

const ParticleSet::Attribute* ParticleSet::find(const std::string& name) const {
    for (const auto& a : attributes_) {
        if (a->name == name) {
            return a.get();
        }
    }
    return nullptr;
}

const ParticleSet::Attribute& ParticleSet::get(const std::string& name, AttributeKind kind) const {
    const Attribute* a = find(name);
    if (a == nullptr) {
        std::string list;
        for (const auto& b : attributes_) {
            list += (list.empty() ? "" : ", ") + b->name;
        }
        throw Error("particle set '" + name_ + "': no attribute '" + name + "'; it has: " + list);
    }
    if (a->kind != kind) {
        throw Error("particle set '" + name_ + "': attribute '" + name + "': expected " +
                    kindName(kind) + ", found " + kindName(a->kind));
    }
    return *a;
}

ParticleSet::Attribute& ParticleSet::add(const std::string& name, AttributeKind kind, bool write) {
    if (name.empty()) {
        throw Error("particle set '" + name_ + "': attribute name is empty");
    }
    if (Attribute* a = find(name)) {
        if (a->kind != kind) {
            throw Error("particle set '" + name_ + "': attribute '" + name + "': expected " +
                        kindName(kind) + ", found " + kindName(a->kind) + " (already registered)");
        }
        return *a;
    }
    auto a = std::make_unique<Attribute>();
    a->name = name;
    a->kind = kind;
    a->write = write;
    const std::size_t n = attributes_.empty() ? 0 : size();
    switch (kind) {
        case AttributeKind::scalar:
            a->data = std::vector<Real>(n);
            break;
        case AttributeKind::vector:
            a->data = VectorField(n);
            break;
        case AttributeKind::label:
            a->data = std::vector<Index>(n);
            break;
    }
    attributes_.push_back(std::move(a));
    return *attributes_.back();
}

std::vector<Real>& ParticleSet::addScalar(const std::string& name, Real initial, bool write) {
    const bool fresh = !has(name);
    Attribute& a = add(name, AttributeKind::scalar, write);
    auto& v = std::get<std::vector<Real>>(a.data);
    if (fresh) {
        a.scalarInitial = initial;
        std::fill(v.begin(), v.end(), initial);
    }
    return v;
}

VectorField& ParticleSet::addVector(const std::string& name, const Vec3& initial, bool write) {
    const bool fresh = !has(name);
    Attribute& a = add(name, AttributeKind::vector, write);
    auto& v = std::get<VectorField>(a.data);
    if (fresh) {
        a.vectorInitial = initial;
        v.fill(initial);
    }
    return v;
}

std::vector<Index>& ParticleSet::addLabel(const std::string& name, Index initial, bool write) {
    const bool fresh = !has(name);
    Attribute& a = add(name, AttributeKind::label, write);
    auto& v = std::get<std::vector<Index>>(a.data);
    if (fresh) {
        a.labelInitial = initial;
        std::fill(v.begin(), v.end(), initial);
    }
    return v;
}

AttributeKind ParticleSet::kindOf(const std::string& name) const {
    const Attribute* a = find(name);
    if (a == nullptr) {
        throw Error("particle set '" + name_ + "': no attribute '" + name + "'");
    }
    return a->kind;
}

std::vector<Real>& ParticleSet::scalar(const std::string& name) {
    return const_cast<std::vector<Real>&>(std::as_const(*this).scalar(name));
}
const std::vector<Real>& ParticleSet::scalar(const std::string& name) const {
    return std::get<std::vector<Real>>(get(name, AttributeKind::scalar).data);
}
VectorField& ParticleSet::vector(const std::string& name) {
    return const_cast<VectorField&>(std::as_const(*this).vector(name));
}
const VectorField& ParticleSet::vector(const std::string& name) const {
    return std::get<VectorField>(get(name, AttributeKind::vector).data);
}
std::vector<Index>& ParticleSet::label(const std::string& name) {
    return const_cast<std::vector<Index>&>(std::as_const(*this).label(name));
}
const std::vector<Index>& ParticleSet::label(const std::string& name) const {
    return std::get<std::vector<Index>>(get(name, AttributeKind::label).data);
}

std::vector<std::string> ParticleSet::attributeNames() const {
    std::vector<std::string> names;
    names.reserve(attributes_.size());
    for (const auto& a : attributes_) {
        names.push_back(a->name);
    }
    return names;
}

bool ParticleSet::written(const std::string& name) const {
    const Attribute* a = find(name);
    if (a == nullptr) {
        throw Error("particle set '" + name_ + "': no attribute '" + name + "'");
    }
    return a->write;
}

void ParticleSet::setWritten(const std::string& name, bool write) {
    Attribute* a = find(name);
    if (a == nullptr) {
        throw Error("particle set '" + name_ + "': no attribute '" + name + "'");
    }
    a->write = write;
}

void ParticleSet::remove(const std::string& name) {
    if (name == "positions") {
        throw Error("particle set '" + name_ + "': 'positions' cannot be removed");
    }
    for (auto it = attributes_.begin(); it != attributes_.end(); ++it) {
        if ((*it)->name == name) {
            attributes_.erase(it);
            return;
        }
    }
}

void ParticleSet::reorder(const std::vector<Index>& permutation) {
    const std::size_t n = size();
    if (permutation.size() != n) {
        throw Error("particle set '" + name_ + "': reorder: expected a permutation of " +
                    std::to_string(n) + " particles, found " + std::to_string(permutation.size()) +
                    " entries");
    }
    // A check costs one pass over n bytes; a bad permutation would silently duplicate
    // particles.
    std::vector<unsigned char> seen(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const Index p = permutation[i];
        if (p < 0 || static_cast<std::size_t>(p) >= n || seen[p]) {
            throw Error("particle set '" + name_ + "': reorder: entry " + std::to_string(i) +
                        ": expected each of 0.." + std::to_string(n) + "-1 once, found " +
                        std::to_string(p) +
                        (p >= 0 && static_cast<std::size_t>(p) < n ? " again" : ""));
        }
        seen[p] = 1;
    }
    // Every array of every attribute, permuted in one parallel sweep over blocks of
    // particles (one fork and join, not one per array).
    std::vector<std::vector<Real>*> reals;
    std::vector<std::vector<Index>*> labels;
    for (auto& a : attributes_) {
        switch (a->kind) {
            case AttributeKind::scalar:
                reals.push_back(&std::get<std::vector<Real>>(a->data));
                break;
            case AttributeKind::vector:
                for (int d = 0; d < 3; ++d) {
                    reals.push_back(&std::get<VectorField>(a->data).component(d));
                }
                break;
            case AttributeKind::label:
                labels.push_back(&std::get<std::vector<Index>>(a->data));
                break;
        }
    }
    std::vector<std::vector<Real>> newReals(reals.size(), std::vector<Real>(n));
    std::vector<std::vector<Index>> newLabels(labels.size(), std::vector<Index>(n));
    constexpr std::int64_t block = 4096;
    const std::int64_t blocks = (static_cast<std::int64_t>(n) + block - 1) / block;
    parallelForAtLeast(0, blocks, 4, [&](std::int64_t b) {
        const std::size_t begin = static_cast<std::size_t>(b * block);
        const std::size_t end = std::min(n, static_cast<std::size_t>((b + 1) * block));
        for (std::size_t a = 0; a < reals.size(); ++a) {
            const Real* from = reals[a]->data();
            Real* to = newReals[a].data();
            for (std::size_t i = begin; i < end; ++i) {
                to[i] = from[permutation[i]];
            }
        }
        for (std::size_t a = 0; a < labels.size(); ++a) {
            const Index* from = labels[a]->data();
            Index* to = newLabels[a].data();
            for (std::size_t i = begin; i < end; ++i) {
                to[i] = from[permutation[i]];
            }
        }
    });
    for (std::size_t a = 0; a < reals.size(); ++a) {
        reals[a]->swap(newReals[a]);
    }
    for (std::size_t a = 0; a < labels.size(); ++a) {
        labels[a]->swap(newLabels[a]);
    }
}

void ParticleSet::keep(const std::vector<Index>& indices) {
    const std::size_t n = size();
    for (std::size_t k = 0; k < indices.size(); ++k) {
        const Index p = indices[k];
        if (p < 0 || static_cast<std::size_t>(p) >= n || (k > 0 && p <= indices[k - 1])) {
            throw Error("particle set '" + name_ + "': keep: entry " + std::to_string(k) +
                        ": expected increasing indices below " + std::to_string(n) + ", found " +
                        std::to_string(p));
        }
    }
    // In place: indices[k] >= k, so each value moves down onto one already read.
    const auto compact = [&](auto& values) {
        for (std::size_t k = 0; k < indices.size(); ++k) {
            values[k] = values[static_cast<std::size_t>(indices[k])];
        }
        values.resize(indices.size());
    };
    for (auto& a : attributes_) {
        switch (a->kind) {
            case AttributeKind::scalar:
                compact(std::get<std::vector<Real>>(a->data));
                break;
            case AttributeKind::vector:
                for (int d = 0; d < 3; ++d) {
                    compact(std::get<VectorField>(a->data).component(d));
                }
                break;
            case AttributeKind::label:
                compact(std::get<std::vector<Index>>(a->data));
                break;
        }
    }
}

void ParticleSet::append(const ParticleSet& other) {
    if (other.attributes_.size() != attributes_.size()) {
        throw Error("particle set '" + name_ + "': append '" + other.name_ +
                    "': expected the same attributes, found " +
                    std::to_string(other.attributes_.size()) + " instead of " +
                    std::to_string(attributes_.size()));
    }
    for (std::size_t k = 0; k < attributes_.size(); ++k) {
        Attribute& a = *attributes_[k];
        const Attribute* b = other.find(a.name);
        if (b == nullptr || b->kind != a.kind) {
            throw Error("particle set '" + name_ + "': append '" + other.name_ + "': expected a " +
                        kindName(a.kind) + " attribute '" + a.name + "', found none");
        }
    }
    for (auto& a : attributes_) {
        const Attribute& b = *other.find(a->name);
        switch (a->kind) {
            case AttributeKind::scalar: {
                auto& v = std::get<std::vector<Real>>(a->data);
                const auto& w = std::get<std::vector<Real>>(b.data);
                v.insert(v.end(), w.begin(), w.end());
                break;
            }
            case AttributeKind::vector: {
                auto& v = std::get<VectorField>(a->data);
                const auto& w = std::get<VectorField>(b.data);
                for (int d = 0; d < 3; ++d) {
                    v.component(d).insert(v.component(d).end(), w.component(d).begin(),
                                          w.component(d).end());
                }
                break;
            }
            case AttributeKind::label: {
                auto& v = std::get<std::vector<Index>>(a->data);
                const auto& w = std::get<std::vector<Index>>(b.data);
                v.insert(v.end(), w.begin(), w.end());
                break;
            }
        }
    }
}

}  // namespace spindrift::sph
