#include "engine/io/checkpoint.hpp"

#include <stdexcept>

#include "engine/io/h5.hpp"

namespace densus {

namespace {
constexpr std::int64_t checkpoint_version = 1;

template <class T>
std::vector<std::int64_t> to_int64(const std::vector<T>& v) {
  return {v.begin(), v.end()};
}
template <class T>
std::vector<T> from_int64(const std::vector<std::int64_t>& v) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::int64_t x : v) out.push_back(static_cast<T>(x));
  return out;
}

void write_wall(H5Writer& h5, const std::string& g, const WallBody& w) {
  h5.dataset(g + "/grains", to_int64(w.grains));
  h5.dataset(g + "/x_offset", w.x_offset);
  h5.dataset(g + "/y_offset", w.y_offset);
  h5.attr(g, "state", std::vector<double>{w.x, w.y, w.vx, w.vy, w.mass, w.fx, w.fy});
}

WallBody read_wall(const H5Reader& h5, const std::string& g) {
  WallBody w;
  w.grains = from_int64<std::uint32_t>(h5.dataset_int64s(g + "/grains"));
  w.x_offset = h5.dataset_doubles(g + "/x_offset");
  w.y_offset = h5.dataset_doubles(g + "/y_offset");
  const std::vector<double> st = h5.attr_doubles(g, "state");
  if (st.size() != 7) throw std::runtime_error(h5.path() + ": bad wall state in " + g);
  w.x = st[0], w.y = st[1], w.vx = st[2], w.vy = st[3], w.mass = st[4], w.fx = st[5],
  w.fy = st[6];
  return w;
}
}  // namespace

void write_checkpoint(const std::string& path, const Scene& s,
                      const std::map<std::string, std::vector<double>>& series,
                      const std::map<std::string, double>& protocol,
                      const std::map<std::string, std::string>& parameters) {
  H5Writer h5(path);
  h5.attr("/", "checkpoint_version", checkpoint_version);
  const Particles& p = s.particles;
  h5.attr("scene", "clock", std::vector<double>{s.dt, s.time, static_cast<double>(s.step),
                                                s.strain, s.box.lx});
  h5.attr("scene", "bulk_range", std::vector<double>{static_cast<double>(p.bulk_begin),
                                                     static_cast<double>(p.bulk_end)});
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"x", &p.x}, {"y", &p.y}, {"vx", &p.vx}, {"vy", &p.vy}, {"omega", &p.omega},
      {"radius", &p.radius}, {"mass", &p.mass}, {"inv_mass", &p.inv_mass},
      {"inv_inertia", &p.inv_inertia}, {"fx", &s.forces.fx}, {"fy", &s.forces.fy},
      {"torque", &s.forces.torque}};
  for (const auto& [name, v] : arrays) h5.dataset(std::string("scene/grains/") + name, *v);
  std::vector<std::int64_t> kind;
  for (Kind k : p.kind) kind.push_back(static_cast<std::int64_t>(k));
  h5.dataset("scene/grains/kind", kind);
  write_wall(h5, "scene/walls/bottom", s.walls.bottom);
  write_wall(h5, "scene/walls/top", s.walls.top);
  h5.attr("scene/walls", "control", std::vector<double>{s.walls.pressure, s.walls.shear_rate});
  const NeighbourList& nl = s.neighbours;
  h5.dataset("scene/neighbours/first", to_int64(nl.first));
  h5.dataset("scene/neighbours/second", to_int64(nl.second));
  h5.dataset("scene/neighbours/history", nl.history);
  h5.dataset("scene/neighbours/x_built", nl.x_built());
  h5.dataset("scene/neighbours/y_built", nl.y_built());
  h5.attr("scene/neighbours", "skin", nl.skin());
  h5.attr("scene/neighbours", "builds", static_cast<std::int64_t>(nl.builds()));
  for (const auto& [name, v] : series) h5.dataset("series/" + name, v);
  for (const auto& [name, v] : protocol) h5.attr("protocol", name, v);
  for (const auto& [name, v] : parameters) h5.attr("parameters", name, v);
  h5.commit();
}

Checkpoint read_checkpoint(const std::string& path) {
  H5Reader h5(path);
  if (h5.attr_int64("/", "checkpoint_version") != checkpoint_version)
    throw std::runtime_error(path + ": checkpoint version differs from this build's");
  Checkpoint c;
  Scene& s = c.scene;
  const std::vector<double> clock = h5.attr_doubles("scene", "clock");
  s.dt = clock.at(0);
  s.time = clock.at(1);
  s.step = static_cast<std::int64_t>(clock.at(2));
  s.strain = clock.at(3);
  s.box.lx = clock.at(4);
  Particles& p = s.particles;
  const std::vector<double> range = h5.attr_doubles("scene", "bulk_range");
  p.bulk_begin = static_cast<std::size_t>(range.at(0));
  p.bulk_end = static_cast<std::size_t>(range.at(1));
  std::pair<const char*, std::vector<double>*> arrays[] = {
      {"x", &p.x}, {"y", &p.y}, {"vx", &p.vx}, {"vy", &p.vy}, {"omega", &p.omega},
      {"radius", &p.radius}, {"mass", &p.mass}, {"inv_mass", &p.inv_mass},
      {"inv_inertia", &p.inv_inertia}, {"fx", &s.forces.fx}, {"fy", &s.forces.fy},
      {"torque", &s.forces.torque}};
  for (auto& [name, v] : arrays) *v = h5.dataset_doubles(std::string("scene/grains/") + name);
  for (std::int64_t k : h5.dataset_int64s("scene/grains/kind"))
    p.kind.push_back(static_cast<Kind>(k));
  for (auto& [name, v] : arrays)
    if (v->size() != p.kind.size())
      throw std::runtime_error(path + ": grain array '" + name + "' has the wrong length");
  s.walls.bottom = read_wall(h5, "scene/walls/bottom");
  s.walls.top = read_wall(h5, "scene/walls/top");
  const std::vector<double> control = h5.attr_doubles("scene/walls", "control");
  s.walls.pressure = control.at(0);
  s.walls.shear_rate = control.at(1);
  s.neighbours = NeighbourList(h5.attr_double("scene/neighbours", "skin"));
  s.neighbours.restore(from_int64<std::uint32_t>(h5.dataset_int64s("scene/neighbours/first")),
                       from_int64<std::uint32_t>(h5.dataset_int64s("scene/neighbours/second")),
                       h5.dataset_doubles("scene/neighbours/history"),
                       h5.dataset_doubles("scene/neighbours/x_built"),
                       h5.dataset_doubles("scene/neighbours/y_built"),
                       static_cast<std::size_t>(h5.attr_int64("scene/neighbours", "builds")));
  if (h5.exists("series"))
    for (const std::string& name : h5.children("series"))
      c.series[name] = h5.dataset_doubles("series/" + name);
  if (h5.exists("protocol"))
    for (const std::string& name : h5.attr_names("protocol"))
      c.protocol[name] = h5.attr_double("protocol", name);
  if (h5.exists("parameters"))
    for (const std::string& name : h5.attr_names("parameters"))
      c.parameters[name] = h5.attr_string("parameters", name);
  return c;
}

}  // namespace densus
