// `helmcal orbit`: the field a satellite sees along its orbit, as a playback profile. SGP4 from a
// TLE (or a Keplerian orbit), IGRF-14 in geodetic north-east-down, the body frame of the chosen
// attitude; PROFILE.csv plays as it is with `helmcal play`.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "common/csv_reader.hpp"
#include "orbit/kepler.hpp"
#include "orbit/orbit_csv.hpp"
#include "orbit/orbit_profile.hpp"
#include "orbit/sgp4.hpp"
#include "orbit/tle.hpp"

namespace helmcal::app {
namespace {

struct OrbitArgs {
  std::string tle_path;
  std::string kepler;
  std::string epoch;
  std::string start;
  double duration_s = 0.0;
  double step_s = 1.0;
  std::string attitude = "inertial";
  double scale = 1.0;
  std::string out_path;
};

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{} {}: cannot open the file; check the path", what, path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

orbit::KeplerElements parse_kepler(const std::string& text, const std::string& epoch) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = text.find(',', at);
    const std::string field = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const std::optional<double> value = parse_double(field);
    if (!value) {
      throw InputError(fmt::format("--kepler '{}': '{}' is not a number; give A_KM,E,I_DEG,RAAN_DEG,ARGP_DEG,M_DEG, "
                                   "e.g. 6878.137,0.001,97.4,10,0,0",
                                   text, field));
    }
    v.push_back(*value);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (v.size() != 6) {
    throw InputError(fmt::format("--kepler '{}': {} values; give six: A_KM,E,I_DEG,RAAN_DEG,ARGP_DEG,M_DEG", text,
                                 v.size()));
  }
  if (epoch.empty()) throw InputError("--kepler needs --epoch ISO, the time of its mean anomaly");
  return {v[0], v[1], v[2], v[3], v[4], v[5], orbit::parse_iso_utc(epoch, "--epoch")};
}

int run_orbit(const OrbitArgs& args) {
  if (args.tle_path.empty() == args.kepler.empty()) {
    throw InputError("give the orbit as exactly one of --tle FILE or --kepler A_KM,E,I_DEG,RAAN_DEG,ARGP_DEG,M_DEG");
  }
  orbit::ProfileRequest request;
  request.start = orbit::parse_iso_utc(args.start, "--start");
  request.duration_s = args.duration_s;
  request.step_s = args.step_s;
  request.attitude = orbit::parse_attitude(args.attitude);
  request.scale = args.scale;
  if (!(args.scale > 0.0)) throw InputError(fmt::format("--scale {}: give a positive factor", args.scale));
  const std::filesystem::path out(args.out_path);
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec)) {
    throw InputError(fmt::format("--out {} is a folder; give the profile's file name, e.g. {}/orbit.csv", args.out_path,
                                 args.out_path));
  }

  std::vector<std::string> comments;
  std::vector<orbit::ProfileRow> rows;
  if (!args.tle_path.empty()) {
    const orbit::Tle tle = orbit::parse_tle_text(read_text(args.tle_path, "--tle"), args.tle_path);
    const orbit::Sgp4 sgp4 = [&] {
      try {
        return orbit::Sgp4(tle);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", args.tle_path, e.what()));
      }
    }();
    const orbit::UtcTime epoch = sgp4.tle().epoch;
    comments.push_back(fmt::format("helmcal orbit: SGP4 (Vallado et al. 2006), TLE {} of {}, epoch {}",
                                   sgp4.tle().catalog_number, args.tle_path, orbit::format_iso_utc(epoch)));
    rows = orbit::orbit_profile(
        [&](const orbit::UtcTime& t) { return sgp4.propagate(orbit::days_between(epoch, t) * 1440.0); }, request);
  } else {
    const orbit::KeplerOrbit kepler(parse_kepler(args.kepler, args.epoch));
    comments.push_back(fmt::format("helmcal orbit: two-body Kepler orbit {} at epoch {}", args.kepler,
                                   orbit::format_iso_utc(kepler.elements().epoch)));
    rows = orbit::orbit_profile(
        [&](const orbit::UtcTime& t) {
          return kepler.propagate_seconds(orbit::days_between(kepler.elements().epoch, t) * 86400.0);
        },
        request);
  }
  comments.push_back(fmt::format("start {}, duration {} s, step {} s, attitude {}, scale {}",
                                 orbit::format_iso_utc(request.start), args.duration_s, args.step_s, args.attitude,
                                 args.scale));
  comments.push_back("field: IGRF-14 main field (IAGA 2024); lat/lon/alt geodetic WGS-84; b_north..b_down in "
                     "geodetic NED; bx..bz in the body frame (inertial = TEME axes, lvlh = x velocity, z nadir)");
  write_file_atomically(out, orbit::format_orbit_csv(rows, comments));
  fmt::print("wrote {} ({} rows, {} s at {} s steps)\n", args.out_path, rows.size(), args.duration_s, args.step_s);
  return kExitDone;
}

}  // namespace

void add_orbit_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<OrbitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "orbit",
      "Write the field a satellite sees along its orbit as a playback profile (CSV): SGP4 from a\n"
      "TLE or a two-body Kepler orbit, the IGRF-14 main field, the body frame of an attitude.\n"
      "Columns t_s,time_utc,lat_deg,lon_deg,alt_km,b_north_ut,b_east_ut,b_down_ut,bx_ut,by_ut,bz_ut.");
  cmd->add_option("--tle", args->tle_path, "file with a two-line element set (an optional name line first)");
  cmd->add_option("--kepler", args->kepler,
                  "classical elements A_KM,E,I_DEG,RAAN_DEG,ARGP_DEG,M_DEG (semi-major axis from the Earth's centre)");
  cmd->add_option("--epoch", args->epoch, "with --kepler: UTC time of the elements, ISO 8601 (2026-12-16T10:00:00Z)");
  cmd->add_option("--start", args->start, "UTC time of the first row, ISO 8601")->required();
  cmd->add_option("--duration-s", args->duration_s, "length of the profile in s")->required();
  cmd->add_option("--step-s", args->step_s, "time between rows in s")->required();
  cmd->add_option("--attitude", args->attitude,
                  "body frame of bx..bz: inertial (TEME axes) or lvlh (x along the velocity, z to nadir)")
      ->capture_default_str();
  cmd->add_option("--scale", args->scale, "factor on bx..bz only (e.g. to fit a small cage)")->capture_default_str();
  cmd->add_option("--out", args->out_path, "the profile CSV to write (replaced atomically)")->required();
  cmd->callback([args, &runner]() { runner.run = [args]() { return run_orbit(*args); }; });
}

}  // namespace helmcal::app
