#include "sequencer/hil_protocol.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace helmcal::sequencer::hil {
namespace {

using nlohmann::json;

ProtocolError malformed(std::string message, std::string id = "") {
  return {ErrorCode::malformed, std::move(message), std::move(id)};
}

json vec_json(const Vec3& v) { return json::array({v(0), v(1), v(2)}); }

std::string line_of(const json& j) {
  // The replies' strings come from parsed (valid UTF-8) input or from us; replace rather than
  // throw should one ever not be.
  return j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

// `key` of `j` as text; nullopt and `error` set when present with another type.
std::optional<std::string> text_at(const json& j, const char* key, std::optional<ProtocolError>& error) {
  const auto it = j.find(key);
  if (it == j.end()) return std::nullopt;
  if (!it->is_string()) {
    error = malformed(fmt::format("\"{}\" must be a string", key));
    return std::nullopt;
  }
  return it->get<std::string>();
}

Parsed parse_hello(const json& j) {
  std::optional<ProtocolError> error;
  Hello h;
  const auto token = text_at(j, "token", error);
  if (error) return *error;
  if (!token) return ProtocolError{ErrorCode::token, "hello without \"token\": give the run's token", ""};
  h.token = *token;
  if (const auto client = text_at(j, "client", error)) h.client = *client;
  if (error) return *error;
  if (const auto it = j.find("rate_hz"); it != j.end()) {
    if (!it->is_number() || !std::isfinite(it->get<double>()) || !(it->get<double>() > 0)) {
      return malformed("\"rate_hz\" must be a positive number (updates per second)");
    }
    h.rate_hz = it->get<double>();
  }
  return Message{h};
}

Parsed parse_set(const json& j) {
  std::optional<ProtocolError> error;
  Set s;
  if (const auto id = text_at(j, "id", error)) s.id = *id;
  if (error) return *error;
  const auto t = j.find("t_s");
  if (t == j.end() || !t->is_number() || !std::isfinite(t->get<double>())) {
    return malformed("set needs \"t_s\": the client's time of the field, a finite number of seconds", s.id);
  }
  s.client_t_s = t->get<double>();
  const auto f = j.find("field_ut");
  if (f == j.end() || !f->is_array() || f->size() != 3) {
    return malformed("set needs \"field_ut\": [bx, by, bz] in uT, the fixture frame", s.id);
  }
  for (int i = 0; i < 3; ++i) {
    const json& v = (*f)[static_cast<std::size_t>(i)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return malformed(fmt::format("\"field_ut\"[{}] must be a finite number (uT)", i), s.id);
    }
    s.field_ut(i) = v.get<double>();
  }
  return Message{s};
}

Parsed parse_subscribe(const json& j) {
  Subscribe s;
  const auto it = j.find("instruments");
  if (it == j.end()) {
    s.instruments = {kSensor, kReference};
    return Message{s};
  }
  if (!it->is_array()) return malformed("\"instruments\" must be a list of \"sensor\", \"reference\"");
  for (const json& name : *it) {
    if (!name.is_string() || (name.get<std::string>() != kSensor && name.get<std::string>() != kReference)) {
      return malformed("\"instruments\" may list only \"sensor\" and \"reference\"");
    }
    s.instruments.push_back(name.get<std::string>());
  }
  return Message{s};
}

}  // namespace

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::malformed: return "malformed";
    case ErrorCode::unknown_type: return "unknown_type";
    case ErrorCode::out_of_reach: return "out_of_reach";
    case ErrorCode::rate_above_budget: return "rate_above_budget";
    case ErrorCode::token: return "token";
    case ErrorCode::fault: return "fault";
  }
  return "?";
}

Parsed parse_message(std::string_view line) {
  if (line.size() > kMaxLineBytes) return malformed(fmt::format("line longer than {} bytes", kMaxLineBytes));
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const json j = json::parse(line.begin(), line.end(), nullptr, false);
  if (j.is_discarded()) return malformed("not a JSON object: send one JSON object per line");
  if (!j.is_object()) return malformed("not a JSON object: send one JSON object per line");
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) return malformed("no \"type\": give one of hello, set, read, subscribe, status");
  const std::string t = type->get<std::string>();
  if (t == "hello") return parse_hello(j);
  if (t == "set") return parse_set(j);
  if (t == "read") return Message{Read{}};
  if (t == "subscribe") return parse_subscribe(j);
  if (t == "status") return Message{Status{}};
  return ProtocolError{ErrorCode::unknown_type,
                       fmt::format("unknown message type \"{}\": give one of hello, set, read, subscribe, status",
                                   t.size() > 40 ? t.substr(0, 40) + "..." : t),
                       ""};
}

std::string hello_reply(double budget_hz, int client_timeout_ms, const std::string& run_dir) {
  return line_of({{"type", "hello"}, {"budget_hz", budget_hz}, {"client_timeout_ms", client_timeout_ms}, {"run_dir", run_dir}});
}

std::string applied_reply(const std::string& id, double received_t_s, double applied_t_s, const Vec3& field_ut,
                          const Vec3& set_a, const Vec3& read_a) {
  return line_of({{"type", "applied"},
                  {"id", id},
                  {"received_t_s", received_t_s},
                  {"applied_t_s", applied_t_s},
                  {"field_ut", vec_json(field_ut)},
                  {"set_a", vec_json(set_a)},
                  {"read_a", vec_json(read_a)}});
}

std::string sample_reply(const char* instrument, double t_s, const Vec3& field_ut) {
  return line_of({{"type", "sample"}, {"instrument", instrument}, {"t_s", t_s}, {"field_ut", vec_json(field_ut)}});
}

std::string status_reply(const StatusValues& s) {
  return line_of({{"type", "status"},
                  {"state", s.state},
                  {"updates", s.updates},
                  {"refused", s.refused},
                  {"timeouts", s.timeouts},
                  {"last_error", s.last_error},
                  {"budget_hz", s.budget_hz},
                  {"client_timeout_ms", s.client_timeout_ms}});
}

std::string error_reply(const ProtocolError& e) {
  json j{{"type", "error"}, {"code", to_string(e.code)}, {"message", e.message}};
  if (!e.id.empty()) j["id"] = e.id;
  return line_of(j);
}

}  // namespace helmcal::sequencer::hil
