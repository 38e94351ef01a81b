#pragma once
// Checkpoints: the complete state of a run at a sample boundary, so that a killed run resumes
// and, with one thread and the same build, continues bit for bit. Also the "final state" file
// from which another point may start (continuation along a campaign path).
//
// Layout (HDF5): /scene (box, grains, forces, walls, neighbour list with history and its
// rebuild reference, clock), /series/<name> (the observables sampled so far) and attributes
// /protocol/<name> (the run loop's own counters).
#include <map>
#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace densus {

struct Checkpoint {
  Scene scene;
  std::map<std::string, std::vector<double>> series;
  std::map<std::string, double> protocol;
  std::map<std::string, std::string> parameters;  ///< the run's parameters, as text
};

/// Writes atomically (temporary file + rename).
void write_checkpoint(const std::string& path, const Scene& s,
                      const std::map<std::string, std::vector<double>>& series,
                      const std::map<std::string, double>& protocol,
                      const std::map<std::string, std::string>& parameters);
/// Reads a checkpoint; throws std::runtime_error naming the file if it is incomplete.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace densus
