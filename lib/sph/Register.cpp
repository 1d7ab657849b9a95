#include "core/Dictionary.h"
#include "sph/Kernel.h"

#include <memory>

namespace spindrift::sph {

namespace {

template <class K>
void addKernel(Registry<Kernel, Real>& r) {
    r.add(K::typeName, [](const Dictionary&, Real H) { return std::make_unique<Kernel>(K(H)); });
}

}  // namespace

void registerKernels(Registry<Kernel, Real>& r) {
    addKernel<CubicSplineKernel>(r);
    addKernel<WendlandC2Kernel>(r);
    addKernel<WendlandC4Kernel>(r);
    addKernel<Poly6Kernel>(r);
    addKernel<SpikyKernel>(r);
    addKernel<Poly6SpikyKernel>(r);
}

}  // namespace spindrift::sph
