#pragma once
// Provenance of this build, written into every result file: the git commit (`git describe
// --always --dirty --tags` at every build, engine/version.cmake) and the compiler with its
// flags (at configure time). They live in one generated file (engine/version.cpp.in), so that a
// new commit recompiles that file only.
namespace densus {
const char* git_version();
const char* build_flags();
}  // namespace densus
