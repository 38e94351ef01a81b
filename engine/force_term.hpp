#pragma once
// A force term: one physical mechanism with one job. To add a term:
//   1. write a class deriving from ForceTerm in its own file (engine/<term>.hpp/.cpp),
//      with its own parameter struct checked in its constructor;
//   2. in accumulate(), add its forces and torques into scene.forces and return the power it
//      dissipates (>= 0), so the power ledger gets it under name();
//   3. register it where the pipeline is assembled (engine/pipeline.cpp), enabled only when
//      the run needs it: a term that is off is not in the list and costs nothing.
#include <string_view>

namespace densus {

struct Scene;

class ForceTerm {
 public:
  virtual ~ForceTerm() = default;
  virtual std::string_view name() const = 0;
  /// Adds this term's forces into s.forces; returns the power it dissipates.
  virtual double accumulate(Scene& s) = 0;
};

}  // namespace densus
