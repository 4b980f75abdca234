// Back facets of a tessellated cylinder or cone that its own front hides. The facets of one
// cylinder bound a convex solid, open only at its two end disks. A sight line from the apex
// that meets a facet from behind (the facet faces away from the apex) has entered that
// solid before: through a front facet, which is opaque and hides the point, or through an
// end disk, which needs the apex beyond that end's plane and the cone touching the disk.
// When neither end can be looked into, every back facet is hidden wherever the cone meets
// it, and needs no coverage evaluation: its hit would have no visible part. Mask
// compositing cannot always tell (below a mask sample, as on sub-pixel twigs, it leaks
// weight to hits behind), so skipping such facets is also the more exact image.
#pragma once

#include <cstdint>

#include "core/cone.h"
#include "core/scene.h"

namespace ct {

// True when `prim` is a back facet of an opaque, outward-facing tessellated cylinder or
// cone that the cone can only see through the cylinder's own front (see above). False
// whenever in doubt; only polygons with a TessellatedSurface can be hidden this way.
bool hidden_by_own_front(const Scene& scene, const ConeFrame& cone, uint32_t prim);

}  // namespace ct
