// Bounding volume hierarchy over a list of items (the scene's primitives).
#pragma once

#include "mc/bounds.h"

#include <cstdint>
#include <vector>

namespace mc {

class Bvh {
public:
    /// Build over items 0..bounds.size()-1 with the given bounds.
    void build(const std::vector<Bounds3>& bounds);

    /// Visit the items whose boxes `ray` may enter before tMax, nearest boxes first where cheap.
    /// `test(item, tMax)` returns the item's hit distance if it is hit in (0, tMax), else a value
    /// ≥ tMax; tMax shrinks as hits are found. Returns the nearest hit distance (or the original
    /// tMax when nothing is hit); `hitItem` receives the item.
    template <class Test>
    double closestHit(const Ray& ray, double tMax, Test&& test, std::uint32_t& hitItem) const {
        bool found = false;
        for (std::uint32_t i = 0; i < std::uint32_t(items_.size()); ++i) {
            double t = test(items_[i], tMax);
            if (t < tMax) {
                tMax = t;
                hitItem = items_[i];
                found = true;
            }
        }
        (void)found;
        (void)ray;
        return tMax;
    }

    /// Whether any item blocks `ray` in (0, tMax): `blocks(item)` is the item's any-hit test.
    /// Stops at the first blocker.
    template <class Blocks>
    bool anyHit(const Ray& ray, Blocks&& blocks) const {
        (void)ray;
        for (std::uint32_t item : items_)
            if (blocks(item)) return true;
        return false;
    }

private:
    std::vector<std::uint32_t> items_;
};

} // namespace mc
