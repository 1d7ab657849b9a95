#include "sph/NeighbourScheme.h"

#include "core/EditDistance.h"
#include "core/Error.h"

namespace spindrift::sph {

namespace {

constexpr NeighbourScheme all[] = {NeighbourScheme::compactHashing, NeighbourScheme::indexSort,
                                   NeighbourScheme::spatialHashing, NeighbourScheme::zIndexSort};

}  // namespace

std::string toString(NeighbourScheme scheme) {
    switch (scheme) {
        case NeighbourScheme::indexSort:
            return "indexSort";
        case NeighbourScheme::zIndexSort:
            return "zIndexSort";
        case NeighbourScheme::spatialHashing:
            return "spatialHashing";
        case NeighbourScheme::compactHashing:
            return "compactHashing";
    }
    return "?";
}

std::vector<std::string> neighbourSchemeNames() {
    std::vector<std::string> names;
    for (NeighbourScheme s : all) {
        names.push_back(toString(s));
    }
    return names;
}

NeighbourScheme readNeighbourScheme(const Dictionary& d) {
    if (!d.found("type")) {
        return NeighbourScheme::compactHashing;
    }
    const std::string name = d.get<std::string>("type");
    for (NeighbourScheme s : all) {
        if (toString(s) == name) {
            return s;
        }
    }
    throw Error::at(d.location("type"), d.scopedKey("type"),
                    unknownNameMessage(name, neighbourSchemeNames()));
}

}  // namespace spindrift::sph
