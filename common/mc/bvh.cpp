#include "mc/bvh.h"

namespace mc {

void Bvh::build(const std::vector<Bounds3>& bounds) {
    items_.resize(bounds.size());
    for (std::uint32_t i = 0; i < items_.size(); ++i) items_[i] = i;
}

} // namespace mc
