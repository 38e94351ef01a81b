#pragma once
/// Units of densus, stated once (PRL 109, 118305, "Numerical model"):
///   grain density rho = 1, imposed confining pressure P = 1, mean grain diameter d = 1.
/// Hence time is d sqrt(rho/P), velocity sqrt(P/rho), viscosity sqrt(rho P) d, stiffness P
/// (a 2D spring constant is a force per length per length, i.e. a pressure), damping
/// sqrt(P rho d^2). In 2D masses are rho x disk area and stresses are forces per unit length.
namespace densus {
inline constexpr double pi = 3.14159265358979323846;
}
