#pragma once
// The guard: stops a run that stops being physical, with a message naming the point, the
// step, the particle and the force term, instead of writing NaNs.
#include <stdexcept>
#include <string>

namespace densus {

struct Scene;
class ContactForces;

/// Thrown when the run stops being physical.
struct UnstableRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Largest overlap tolerated, as a fraction of the smaller diameter (kn ~ 1e3 P gives ~1e-3).
inline constexpr double max_tolerated_overlap = 0.2;

/// Throws UnstableRun if a bulk grain's state is not finite, an overlap passes the threshold
/// or the pressure control ran away (gap not positive or not finite).
void check_state(const std::string& point, const Scene& s, const ContactForces& contacts);

}  // namespace densus
