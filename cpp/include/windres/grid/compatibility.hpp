#pragma once
// Full and partial compatibility of buffer profiles (paper Sec. III) and how each maps onto
// reservations of footprints (paper Sec. V).
#include <cstdint>
#include <stdexcept>
#include <string>

#include "windres/grid/footprint.hpp"
#include "windres/grid/reservation.hpp"

namespace windres {

enum class Compatibility : std::uint8_t {
  Partial = 0,  // safety buffers never overlap
  Full = 1,     // additionally, no safety buffer enters another drone's wind buffer
};

inline Compatibility parse_compatibility(const std::string& s) {
  if (s == "partial") return Compatibility::Partial;
  if (s == "full") return Compatibility::Full;
  throw std::invalid_argument("compatibility mode must be 'full' or 'partial', got '" + s + "'");
}

inline const char* to_string(Compatibility c) { return c == Compatibility::Full ? "full" : "partial"; }

// Safety tiles are reserved exclusively; wind tiles non-exclusively (full) or only recorded (partial).
inline ReservationKind reservation_kind(BufferKind buffer, Compatibility mode) {
  if (buffer == BufferKind::Safety) return ReservationKind::Exclusive;
  return mode == Compatibility::Full ? ReservationKind::NonExclusive : ReservationKind::WindRecord;
}

// Do buffers of these kinds of two different drones clash under the mode?
inline bool kinds_clash(BufferKind a, BufferKind b, Compatibility mode) {
  if (a == BufferKind::Safety && b == BufferKind::Safety) return true;
  if (a == BufferKind::Wind && b == BufferKind::Wind) return false;
  return mode == Compatibility::Full;
}

}  // namespace windres
