// The hil protocol's parser and replies (sequencer/hil_protocol.hpp), and what a client may ask
// (sequencer/hil_reach.hpp): each bad line names what is wrong, nothing in it is taken.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sequencer/hil_protocol.hpp"
#include "sequencer/hil_reach.hpp"
#include "sequencer/supply_figures.hpp"

namespace hil_protocol_test {

using namespace helmcal::sequencer::hil;
using helmcal::sequencer::SupplyFigures;

ProtocolError error_of(std::string_view line) {
  const Parsed p = parse_message(line);
  EXPECT_TRUE(std::holds_alternative<ProtocolError>(p)) << line;
  return std::holds_alternative<ProtocolError>(p) ? std::get<ProtocolError>(p) : ProtocolError{};
}

template <typename T>
T message_of(std::string_view line) {
  const Parsed p = parse_message(line);
  const auto* m = std::get_if<Message>(&p);
  EXPECT_TRUE(m != nullptr) << line << ": " << (m ? "" : std::get<ProtocolError>(p).message);
  if (m == nullptr || !std::holds_alternative<T>(*m)) {
    ADD_FAILURE() << line << " is not the expected message";
    return T{};
  }
  return std::get<T>(*m);
}

TEST(HilProtocol, ASetCarriesItsFieldIdAndTime) {
  const Set s = message_of<Set>(R"({"type":"set","id":"c-7","t_s":1.5,"field_ut":[10,-20.5,30]})");
  EXPECT_EQ(s.id, "c-7");
  EXPECT_DOUBLE_EQ(s.client_t_s, 1.5);
  EXPECT_DOUBLE_EQ(s.field_ut(0), 10.0);
  EXPECT_DOUBLE_EQ(s.field_ut(1), -20.5);
  EXPECT_DOUBLE_EQ(s.field_ut(2), 30.0);
}

TEST(HilProtocol, HelloCarriesTheTokenAndTheRate) {
  const Hello h = message_of<Hello>("{\"type\":\"hello\",\"token\":\"abc\",\"client\":\"bdot\",\"rate_hz\":25}\r");
  EXPECT_EQ(h.token, "abc");
  EXPECT_EQ(h.client, "bdot");
  ASSERT_TRUE(h.rate_hz.has_value());
  EXPECT_DOUBLE_EQ(*h.rate_hz, 25.0);
  EXPECT_EQ(error_of(R"({"type":"hello","client":"x"})").code, ErrorCode::token);
  EXPECT_EQ(error_of(R"({"type":"hello","token":"a","rate_hz":-1})").code, ErrorCode::malformed);
}

TEST(HilProtocol, SubscribeListsItsInstruments) {
  EXPECT_EQ(message_of<Subscribe>(R"({"type":"subscribe"})").instruments.size(), 2u);
  EXPECT_EQ(message_of<Subscribe>(R"({"type":"subscribe","instruments":["sensor"]})").instruments,
            std::vector<std::string>{"sensor"});
  EXPECT_TRUE(message_of<Subscribe>(R"({"type":"subscribe","instruments":[]})").instruments.empty());
  EXPECT_NE(error_of(R"({"type":"subscribe","instruments":["gyro"]})").message.find("sensor"), std::string::npos);
}

TEST(HilProtocol, EachBadLineNamesWhatIsWrong) {
  EXPECT_EQ(error_of("not json").code, ErrorCode::malformed);
  EXPECT_EQ(error_of("[1,2,3]").code, ErrorCode::malformed);
  EXPECT_EQ(error_of("").code, ErrorCode::malformed);
  EXPECT_NE(error_of(R"({"t_s":1})").message.find("\"type\""), std::string::npos);
  const ProtocolError unknown = error_of(R"({"type":"launch"})");
  EXPECT_EQ(unknown.code, ErrorCode::unknown_type);
  EXPECT_NE(unknown.message.find("launch"), std::string::npos);
  const ProtocolError no_field = error_of(R"({"type":"set","id":"a","t_s":0})");
  EXPECT_NE(no_field.message.find("field_ut"), std::string::npos);
  EXPECT_EQ(no_field.id, "a");
  EXPECT_NE(error_of(R"({"type":"set","t_s":0,"field_ut":[1,2]})").message.find("field_ut"), std::string::npos);
  EXPECT_NE(error_of(R"({"type":"set","t_s":0,"field_ut":[1,"2",3]})").message.find("[1]"), std::string::npos);
  EXPECT_NE(error_of(R"({"type":"set","field_ut":[1,2,3]})").message.find("t_s"), std::string::npos);
  EXPECT_NE(error_of(R"({"type":"set","id":5,"t_s":0,"field_ut":[1,2,3]})").message.find("\"id\""), std::string::npos);
  EXPECT_NE(error_of(std::string(kMaxLineBytes + 1, ' ')).message.find("longer"), std::string::npos);
}

TEST(HilProtocol, RepliesAreOneJsonObjectALine) {
  const std::string e = error_reply({ErrorCode::out_of_reach, "too far", "c-1"});
  ASSERT_EQ(e.back(), '\n');
  const auto j = nlohmann::json::parse(e);
  EXPECT_EQ(j.at("type"), "error");
  EXPECT_EQ(j.at("code"), "out_of_reach");
  EXPECT_EQ(j.at("id"), "c-1");
  const auto a = nlohmann::json::parse(applied_reply("c-2", 1.0, 1.01, Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0.2, 0.3)));
  EXPECT_EQ(a.at("type"), "applied");
  EXPECT_DOUBLE_EQ(a.at("field_ut")[2].get<double>(), 3.0);
  const auto s = nlohmann::json::parse(sample_reply(kReference, 2.5, Vec3(4, 5, 6)));
  EXPECT_EQ(s.at("instrument"), "reference");
  EXPECT_DOUBLE_EQ(s.at("t_s").get<double>(), 2.5);
  StatusValues values;
  values.state = "zero";
  values.updates = 3;
  values.budget_hz = 40.0;
  const auto st = nlohmann::json::parse(status_reply(values));
  EXPECT_EQ(st.at("updates"), 3);
  EXPECT_DOUBLE_EQ(st.at("budget_hz").get<double>(), 40.0);
}

Reach simple_reach() {
  Reach r;
  r.coil_matrix_ut_per_a = Mat3::Identity() * 40.0;
  r.earth_field_ut = Vec3(20.0, 0.0, 40.0);
  r.max_current_a = 3.0;
  r.max_slew_a_per_s = 20.0;
  return r;
}

TEST(HilReach, AFieldWithinTheLimitGivesItsCurrents) {
  const ReachCheck c = check_reach(simple_reach(), Vec3(60.0, 0.0, 0.0), std::nullopt, 0.02);
  EXPECT_TRUE(c.refusal.empty()) << c.refusal;
  EXPECT_NEAR(c.current_a(0), 1.0, 1e-12);   // (60 - 20) / 40
  EXPECT_NEAR(c.current_a(2), -1.0, 1e-12);  // (0 - 40) / 40
}

TEST(HilReach, AFieldBeyondTheCurrentLimitIsRefusedNamingTheAxis) {
  const ReachCheck c = check_reach(simple_reach(), Vec3(0.0, 0.0, 200.0), std::nullopt, 0.02);
  EXPECT_NE(c.refusal.find("on z"), std::string::npos) << c.refusal;
  EXPECT_NE(c.refusal.find("max_current_a"), std::string::npos) << c.refusal;
}

TEST(HilReach, AStepBeyondTheSlewOfOnePeriodIsRefusedOnceAFieldIsApplied) {
  // 20 A/s over 0.02 s: 0.4 A per update. 1.0 A away is refused; from nothing it ramps.
  const Vec3 from_a(0.0, 0.0, -1.0);
  const ReachCheck far = check_reach(simple_reach(), Vec3(60.0, 0.0, 0.0), from_a, 0.02);
  EXPECT_NE(far.refusal.find("max_slew_a_per_s"), std::string::npos) << far.refusal;
  EXPECT_TRUE(check_reach(simple_reach(), Vec3(60.0, 0.0, 0.0), std::nullopt, 0.02).refusal.empty());
  EXPECT_TRUE(check_reach(simple_reach(), Vec3(32.0, 0.0, 0.0), from_a, 0.02).refusal.empty());  // 0.3 A
}

TEST(HilReach, TheAmbientChangeCancelledIsTakenOutWithTheEarthField) {
  // d = (4, 0, -8) uT cancelled too: I = K^-1 (b - E_hat - d), (60 - 20 - 4) / 40 and (0 - 40 + 8) / 40.
  const ReachCheck c = check_reach(simple_reach(), Vec3(60.0, 0.0, 0.0), std::nullopt, 0.02, Vec3(4.0, 0.0, -8.0));
  EXPECT_TRUE(c.refusal.empty()) << c.refusal;
  EXPECT_NEAR(c.current_a(0), 0.9, 1e-12);
  EXPECT_NEAR(c.current_a(2), -0.8, 1e-12);
}

TEST(HilReach, TheBudgetFollowsTheLinksPace) {
  SupplyFigures unpaced;
  SupplyFigures paced = unpaced;
  paced.link_min_interval_s = {1.0 / 30.0};  // 30 requests per s, a Riden's pace
  const double fast_hz = update_budget_hz(unpaced);
  const double slow_hz = update_budget_hz(paced);
  EXPECT_GT(fast_hz, 0.0);
  EXPECT_LT(slow_hz, fast_hz);
  // At 30 requests per s an update of several requests cannot come more often than 30 per s.
  EXPECT_LT(slow_hz, 30.0);
}

}  // namespace hil_protocol_test
