#include "engine/guard.hpp"

#include <cmath>
#include <sstream>

#include "engine/contact_forces.hpp"
#include "engine/scene.hpp"

namespace densus {

void check_state(const std::string& point, const Scene& s, const ContactForces& c) {
  auto fail = [&](const std::string& what) {
    std::ostringstream m;
    m << "point " << point << ", step " << s.step << " (strain " << s.strain << "): " << what;
    throw UnstableRun(m.str());
  };
  const Particles& g = s.particles;
  for (std::size_t i = g.bulk_begin; i < g.bulk_end; ++i) {
    if (std::isfinite(g.x[i] + g.y[i] + g.vx[i] + g.vy[i] + g.omega[i])) continue;
    std::ostringstream what;
    what << "grain " << i << " has a non-finite state";
    if (!std::isfinite(s.forces.fx[i] + s.forces.fy[i] + s.forces.torque[i]))
      what << " after a non-finite force (cause: a force term; check dt_fraction against the "
              "stiffest term)";
    else
      what << " (cause: the velocity update; check dt_fraction and the drag/lubrication terms)";
    fail(what.str());
  }
  if (c.max_relative_overlap > max_tolerated_overlap)
    fail("an overlap of " + std::to_string(c.max_relative_overlap) +
         " of a diameter (cause: contacts; dt too large or kn too small for P)");
  if (!std::isfinite(s.walls.top.y) || !(s.walls.gap() > 0.0))
    fail("the pressure control ran away (gap " + std::to_string(s.walls.gap()) +
         "; cause: top wall under P)");
}

}  // namespace densus
