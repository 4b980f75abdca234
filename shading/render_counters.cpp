#include "shading/render_counters.h"

namespace ct {

RenderCounters& RenderCounters::operator+=(const RenderCounters& o) {
  for (int k = 0; k < static_cast<int>(ConeKind::count); ++k) cones[k] += o.cones[k];
  add_counters(*this, o, kRayCounters);
  add_counters(*this, o, kHitListCounters);
  add_counters(*this, o, kShadowCounters);
  add_counters(*this, o, kAmbientCounters);
  add_counters(*this, o, kReflectionCounters);
  add_counters(*this, o, kRefractionCounters);
  return *this;
}

ConeCounters RenderCounters::total() const {
  ConeCounters t;
  for (const ConeCounters& c : cones) t += c;
  return t;
}

}  // namespace ct
