#pragma once
// The hardware-in-the-loop protocol of `helmcal hil` (docs/hil.md): one JSON object per line over
// TCP, each with a "type". This file is the parser of the client's lines and the text of the
// server's replies; it does no I/O, so it is unit-tested and fuzzed (fuzz/hil_message_target.cpp)
// apart from the socket and the lab.
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hardware/units.hpp"

namespace helmcal::sequencer::hil {

using hardware::Vec3;

// The first message of a connection: the run's token, who the client is, and the update rate it
// means to keep (checked against the lab's budget).
struct Hello {
  std::string token;
  std::string client;
  std::optional<double> rate_hz;
};

// A field to apply, in the fixture frame (uT): `id` and `t_s` are the client's own (its command
// number and simulation time), echoed in the reply and recorded.
struct Set {
  std::string id;
  double client_t_s = 0.0;
  Vec3 field_ut = Vec3::Zero();
};

// The latest sample of each instrument, once.
struct Read {};

// Every new sample of the named instruments pushed as it comes; an empty list stops the pushes.
struct Subscribe {
  std::vector<std::string> instruments;
};

struct Status {};

using Message = std::variant<Hello, Set, Read, Subscribe, Status>;

// Why a line was refused: the error reply's "code", and a sentence for a person.
enum class ErrorCode { malformed, unknown_type, out_of_reach, rate_above_budget, token, fault };
const char* to_string(ErrorCode code);

struct ProtocolError {
  ErrorCode code = ErrorCode::malformed;
  std::string message;
  std::string id;  // the set's id when the line had one, for the reply
};

using Parsed = std::variant<Message, ProtocolError>;

// Instrument names a subscribe may list.
inline constexpr const char* kSensor = "sensor";
inline constexpr const char* kReference = "reference";

// Longest line the server reads; a longer one is refused as malformed (and skipped to its end).
inline constexpr std::size_t kMaxLineBytes = 4096;

// One line, without its newline. Never throws: anything it cannot take is a ProtocolError.
Parsed parse_message(std::string_view line);

// The server's lines, each ending in '\n'.
std::string hello_reply(double budget_hz, int client_timeout_ms, const std::string& run_dir);
std::string applied_reply(const std::string& id, double received_t_s, double applied_t_s, const Vec3& field_ut,
                          const Vec3& set_a, const Vec3& read_a);
std::string sample_reply(const char* instrument, double t_s, const Vec3& field_ut);
struct StatusValues {
  std::string state;        // "connected", "zero" (coils at zero, no field applied yet)
  long updates = 0;         // sets applied in this session
  long refused = 0;         // lines refused in this session
  long timeouts = 0;        // clients dropped for silence in this session
  std::string last_error;   // the last refusal's message; "" when none
  double budget_hz = 0.0;
  int client_timeout_ms = 0;
};
std::string status_reply(const StatusValues& s);
std::string error_reply(const ProtocolError& e);

}  // namespace helmcal::sequencer::hil
