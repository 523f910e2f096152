// The stepsynth version, from CMake's project(VERSION ...) through the
// compile definition STEPSYNTH_VERSION (set on stepsynth_core, PUBLIC).
#pragma once

#ifndef STEPSYNTH_VERSION
#error "STEPSYNTH_VERSION is not defined: build through CMake (stepsynth_core sets it)"
#endif

namespace stepsynth {

/// "MAJOR.MINOR.PATCH", e.g. "0.1.0"; written into every result as stepsynth_version.
inline constexpr const char* kVersion = STEPSYNTH_VERSION;

}  // namespace stepsynth
