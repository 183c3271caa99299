// The live page as an operator sees it: Debian's headless Chromium renders it from the real
// `helmcal run --live` paused half-way through a quick-check dry run, then from `helmcal serve`
// of the finished run folder, from `helmcal play --live` paused mid-playback, and from a live
// server fed a two-sensor campaign's events; the screenshots' pixels are checked (decoded with
// libpng), and the page's text as the browser built it (page_probe.hpp) where text tells.
// Colours are page.css's and page.js's: a change there must change this test.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>

#include "live/live_observer.hpp"
#include "live/live_server.hpp"
#include "tests/live/http_client.hpp"
#include "tests/live/live_url.hpp"
#include "tests/live/page_probe.hpp"
#include "tests/live/two_sensors.hpp"

namespace helmcal::live {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using test_support::BackgroundProcess;
using test_support::TempDir;

struct Rgb {
  int r, g, b;
};
// page.css: the progress fill and its track, the badges.
constexpr Rgb kBarFill{0x2c, 0x7a, 0x3f};
constexpr Rgb kBarTrack{0xe3, 0xe7, 0xec};
constexpr Rgb kBadgePaused{0xb7, 0x79, 0x1f};
constexpr Rgb kBadgeDone{0x25, 0x58, 0xa8};
constexpr Rgb kCanvasBackground{0xfb, 0xfc, 0xfd};
// page.js: one dot colour per sweep.
constexpr Rgb kInitial{0x25, 0x58, 0xa8};
constexpr Rgb kZ180{0x2c, 0x7a, 0x3f};
constexpr Rgb kY180{0xb7, 0x79, 0x1f};
constexpr Rgb kX180{0x8e, 0x3b, 0xa8};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
  bool is(int x, int y, Rgb c, int tolerance = 8) const {
    const unsigned char* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return std::abs(p[0] - c.r) <= tolerance && std::abs(p[1] - c.g) <= tolerance && std::abs(p[2] - c.b) <= tolerance;
  }
};

std::optional<Image> read_png(const fs::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return std::nullopt;
  image.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return std::nullopt;
  return out;
}

// The event stream never ends, so Chromium's --virtual-time-budget would wait forever: --timeout
// takes the picture `timeout_ms` after the load began.
std::optional<Image> screenshot_after(unsigned short port, const fs::path& dir, const std::string& name, int timeout_ms) {
  const fs::path profile = dir / (name + "-profile");
  const fs::path png = dir / (name + ".png");
  fs::create_directories(profile);
  const std::string cmd = "HOME='" + dir.string() + "' timeout 60 /usr/bin/chromium --headless --no-sandbox "
                          "--disable-gpu --disable-background-networking --disable-component-update --disable-sync "
                          "--disable-quic --no-first-run --user-data-dir='" + profile.string() +
                          "' --window-size=1280,1000 --timeout=" + std::to_string(timeout_ms) + " --screenshot='" + png.string() +
                          "' http://127.0.0.1:" + std::to_string(port) + "/ >'" + (dir / (name + ".log")).string() +
                          "' 2>&1";
  std::system(cmd.c_str());
  return read_png(png);
}

// The page's maps and readings (page_probe.hpp) once its badge shows `state`.
json page_maps(unsigned short port, const fs::path& dir, const std::string& name, const std::string& state) {
  const fs::path folder = dir / name;
  fs::create_directories(folder);
  test::PageProbe probe(folder, dir / (name + ".log"));
  if (!probe.open("http://127.0.0.1:" + std::to_string(port) + "/")) return nullptr;
  const json text = probe.evaluate_until(
      test::kCoverageMapsExpression,
      [&state](const json& v) { return v.is_string() && json::parse(v.get<std::string>()).value("state", "") == state; },
      std::chrono::seconds(30));
  return text.is_string() ? json::parse(text.get<std::string>()) : json(nullptr);
}

// Pixels of colour `c` in the rows [y0, y1).
long count(const Image& im, Rgb c, int y0, int y1, int tolerance = 8) {
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(im.height, y1); ++y)
    for (int x = 0; x < im.width; ++x) n += im.is(x, y, c, tolerance) ? 1 : 0;
  return n;
}

// The header: the first 50 rows (the state badge sits in it).
constexpr int kHeaderRows = 50;

// A picture of the page once it shows its state: 3 s after the load is time enough for the
// snapshot event and one frame on a quiet machine, not beside a sanitized suite, where Chromium's
// own start can take most of it (a blank picture was seen). So the picture is taken again, later,
// until the header's state badge (paused or done, the states these tests photograph) is in it;
// the last picture is returned either way, for the test to judge.
std::optional<Image> screenshot(unsigned short port, const fs::path& dir, const std::string& name) {
  std::optional<Image> shot;
  for (int timeout_ms : {3000, 8000, 20000}) {
    shot = screenshot_after(port, dir, name, timeout_ms);
    if (shot && count(*shot, kBadgePaused, 0, kHeaderRows) + count(*shot, kBadgeDone, 0, kHeaderRows) > 100) break;
  }
  return shot;
}

// Rows where a progress fill of at least 20 px ends in at least 20 px of empty track: a bar
// part-way, neither empty nor full.
int part_filled_bar_rows(const Image& im) {
  int rows = 0;
  for (int y = 0; y < im.height; ++y) {
    int fill = 0;
    for (int x = 0; x < im.width; ++x) {
      if (im.is(x, y, kBarFill, 4)) { ++fill; continue; }
      if (fill >= 20) {
        int track = 0;
        // Anti-aliasing may blend a pixel or two at the fill's end.
        for (int k = x; k < std::min(im.width, x + 24); ++k) track += im.is(k, y, kBarTrack, 3) ? 1 : 0;
        if (track >= 20) { ++rows; break; }
      }
      fill = 0;
    }
  }
  return rows;
}

// The coverage map is the first canvas on the page (440 x 230, background #fbfcfd, told from the
// sections' white by an exact match): its rows.
std::pair<int, int> coverage_rows(const Image& im) {
  for (int y = 0; y < im.height; ++y) {
    if (count(im, kCanvasBackground, y, y + 1, 0) > 300) return {y, y + 230};
  }
  return {0, 0};
}

// Every canvas's rows, top to bottom: runs of at least 200 rows that each hold over 300 pixels of
// the canvas background (a canvas is 230 rows; the dots and disc outlines leave most of a row).
std::vector<std::pair<int, int>> canvas_rows(const Image& im) {
  std::vector<std::pair<int, int>> out;
  int start = -1;
  for (int y = 0; y <= im.height; ++y) {
    const bool in = y < im.height && count(im, kCanvasBackground, y, y + 1, 0) > 300;
    if (in && start < 0) start = y;
    if (!in && start >= 0) {
      if (y - start >= 200) out.emplace_back(start, y);
      start = -1;
    }
  }
  return out;
}

struct Dots {
  long initial = 0, z180 = 0, y180 = 0, x180 = 0;
};
Dots dots_in_rows(const Image& im, int y0, int y1) {
  return {count(im, kInitial, y0, y1), count(im, kZ180, y0, y1), count(im, kY180, y0, y1), count(im, kX180, y0, y1)};
}
Dots coverage_dots(const Image& im) {
  const auto [y0, y1] = coverage_rows(im);
  return dots_in_rows(im, y0, y1);
}
// The legend under the map ("* initial (24)" in the sweep's colour), below the caption.
Dots legend_dots(const Image& im) {
  const auto [y0, y1] = coverage_rows(im);
  return dots_in_rows(im, y1, y1 + 90);
}

TEST(LiveBrowser, ChromiumShowsTheProgressAndCoveragePartFilledMidRunAndDoneAfter) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh)";
  TempDir dir("live-browser");
  const fs::path run_dir = dir.path() / "run";
  BackgroundProcess run({HELMCAL_BINARY, "run", std::string(HELMCAL_SOURCE_DIR) + "/procedures/quick-check.yaml", "--yes",
             "--live", "--out", run_dir.string()},
            dir.path(), dir.path() / "run.log");
  const auto url = test::wait_for_url(run);
  ASSERT_TRUE(url) << run.output();
  test::EventStream stream(url->port);
  // Pause six points into the second sweep (z180, points 25-48; a point takes about 90 ms, so
  // the pause lands long before the sweep ends).
  long points_done = 0;
  for (auto e = stream.next(30s); e && points_done < 30; e = stream.next(30s)) points_done = e->value("points_done", points_done);
  ASSERT_EQ(points_done, 30) << run.output();
  ASSERT_EQ(test::control(url->port, "pause", url->token).status, 200);
  bool paused = false;
  for (auto e = stream.next(30s); e && !paused; e = stream.next(30s)) paused = e->value("state", "") == "paused";
  ASSERT_TRUE(paused) << run.output();

  const auto mid = screenshot(url->port, dir.path(), "mid");
  ASSERT_TRUE(mid) << "no screenshot: " << test_support::read_text(dir.path() / "mid.log");
  EXPECT_EQ(mid->width, 1280);
  EXPECT_GT(count(*mid, kBadgePaused, 0, kHeaderRows), 100) << "no paused badge";
  EXPECT_EQ(count(*mid, kBadgeDone, 0, kHeaderRows), 0) << "done badge mid-run";
  EXPECT_GE(part_filled_bar_rows(*mid), 8) << "no part-filled progress bar";
  const Dots mid_dots = coverage_dots(*mid);
  EXPECT_GT(mid_dots.initial, 24 * 8) << "the first sweep's points are not on the coverage map";
  EXPECT_GT(mid_dots.z180, 8) << "the second sweep's first points are not on the coverage map";
  EXPECT_EQ(mid_dots.y180 + mid_dots.x180, 0) << "points of sweeps not yet run on the coverage map";
  EXPECT_EQ(legend_dots(*mid).y180 + legend_dots(*mid).x180, 0) << "sweeps not yet run in the legend";

  ASSERT_EQ(test::control(url->port, "resume", url->token).status, 200);
  bool done = false;
  for (auto e = stream.next(30s); e && !done; e = stream.next(30s)) done = (*e)["type"] == "done";
  ASSERT_TRUE(done) << run.output();
  ASSERT_EQ(run.wait(30s).code, 0) << run.output();

  // After the run: `helmcal serve` of its folder.
  BackgroundProcess serve({HELMCAL_BINARY, "serve", run_dir.string()}, dir.path(), dir.path() / "serve.log");
  const auto serve_url = test::wait_for_url(serve);
  ASSERT_TRUE(serve_url) << serve.output();
  const auto end = screenshot(serve_url->port, dir.path(), "end");
  ASSERT_TRUE(end) << "no screenshot: " << test_support::read_text(dir.path() / "end.log");
  EXPECT_GT(count(*end, kBadgeDone, 0, kHeaderRows), 100) << "no done badge";
  EXPECT_EQ(count(*end, kBadgePaused, 0, kHeaderRows), 0);
  EXPECT_EQ(part_filled_bar_rows(*end), 0) << "a progress bar short of full after the run";
  EXPECT_GT(count(*end, kBarFill, kHeaderRows, end->height), count(*mid, kBarFill, kHeaderRows, mid->height))
      << "the bars did not grow";
  // Every sweep visits the same 24 targets, so the last sweep's dots cover the others' on the map;
  // the legend names all four.
  EXPECT_GT(coverage_dots(*end).x180, 24 * 8) << "the last sweep's points are not on the coverage map";
  const Dots legend = legend_dots(*end);
  EXPECT_GT(legend.initial, 10);
  EXPECT_GT(legend.z180, 10);
  EXPECT_GT(legend.y180, 10);
  EXPECT_GT(legend.x180, 10);
  // One sensor: one map, as before sensors had names, with no title over it.
  const json end_page = page_maps(serve_url->port, dir.path(), "end-page", "done");
  ASSERT_TRUE(end_page.is_object()) << "no answer from the page: " << test_support::read_text(dir.path() / "end-page.log");
  ASSERT_EQ(end_page["maps"].size(), 1u) << end_page.dump();
  EXPECT_FALSE(end_page["maps"][0]["title_shown"].get<bool>()) << end_page.dump();
  EXPECT_EQ(end_page["maps"][0]["canvases"], 1);
  EXPECT_EQ(end_page["maps"][0]["legend"],
            json({"\u25cf initial (24)", "\u25cf z180 (24)", "\u25cf y180 (24)", "\u25cf x180 (24)"}));
  EXPECT_TRUE(end_page["sensors"].empty()) << "one sensor's reading is the plain sensor row";
  serve.signal(SIGINT);
  serve.wait(10s);
  // For a person to look at: HELMCAL_KEEP_SCREENSHOTS=<folder> keeps both pictures.
  if (const char* keep = std::getenv("HELMCAL_KEEP_SCREENSHOTS")) {
    fs::create_directories(keep);
    for (const char* f : {"mid.png", "end.png"})
      fs::copy_file(dir.path() / f, fs::path(keep) / f, fs::copy_options::overwrite_existing);
  }
}

// The playback panel of `helmcal play --live`, paused 30 updates into an 80-update profile: the
// panel's canvas (the first canvas on the page while a playback runs) holds the three axes'
// traces in page.js's axis colours, and the progress bar counts updates, part-way.
TEST(LiveBrowser, ChromiumShowsThePlaybackPanelWithEachAxisTraceMidPlayback) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh)";
  TempDir dir("live-browser-play");
  {
    std::ofstream profile(dir.path() / "orbit.csv");
    profile << "t_s,bx_ut,by_ut,bz_ut\n";
    for (int i = 0; i < 80; ++i) {
      // 0.15 s apart: the default simulated lab needs about 0.115 s per update (the reference's
      // reading at 20 Hz, the readback settle), so ten updates a second would be refused
      // (sequencer/playback_pace.hpp).
      const double t = 0.15 * i;
      profile << t << "," << 20 * std::sin(t / 2) << "," << 15 * std::cos(t / 3) << "," << 10 * std::sin(t / 1.5) << "\n";
    }
  }
  BackgroundProcess play({HELMCAL_BINARY, "play", (dir.path() / "orbit.csv").string(), "--yes", "--live", "--out",
              (dir.path() / "run").string()},
             dir.path(), dir.path() / "play.log");
  const auto url = test::wait_for_url(play);
  ASSERT_TRUE(url) << play.output();
  test::EventStream stream(url->port);
  long updates = 0;
  for (auto e = stream.next(30s); e && updates < 30; e = stream.next(30s)) {
    if ((*e)["type"] == "playback") updates = (*e)["playback"]["updates_done"].get<long>();
  }
  ASSERT_EQ(updates, 30) << play.output();
  ASSERT_EQ(test::control(url->port, "pause", url->token).status, 200);
  bool paused = false;
  for (auto e = stream.next(30s); e && !paused; e = stream.next(30s)) paused = e->value("state", "") == "paused";
  ASSERT_TRUE(paused) << play.output();

  const auto shot = screenshot(url->port, dir.path(), "playback");
  ASSERT_TRUE(shot) << "no screenshot: " << test_support::read_text(dir.path() / "playback.log");
  EXPECT_GT(count(*shot, kBadgePaused, 0, kHeaderRows), 100) << "no paused badge";
  EXPECT_GE(part_filled_bar_rows(*shot), 8) << "the updates' progress bar is not part-filled";
  const auto [y0, y1] = coverage_rows(*shot);  // the first canvas: the playback's
  ASSERT_GT(y1, y0) << "no canvas found";
  // page.js's axisColours: x #2558a8, y #2c7a3f, z #b7791f; each trace is a 2 px line.
  EXPECT_GT(count(*shot, kInitial, y0, y0 + 200), 150) << "no x trace";
  EXPECT_GT(count(*shot, kZ180, y0, y0 + 200), 150) << "no y trace";
  EXPECT_GT(count(*shot, kY180, y0, y0 + 200), 150) << "no z trace";

  ASSERT_EQ(test::control(url->port, "resume", url->token).status, 200);
  EXPECT_EQ(play.wait(60s).code, 0) << play.output();
  if (const char* keep = std::getenv("HELMCAL_KEEP_SCREENSHOTS")) {
    fs::create_directories(keep);
    fs::copy_file(dir.path() / "playback.png", fs::path(keep) / "playback.png", fs::copy_options::overwrite_existing);
  }
}

// A campaign of two sensors: the real live server, fed the engine's point events through the
// real observer (24 points of the initial sweep with both sensors, then 6 of z180 with the
// primary only, the optional boom left out), paused. The page must draw one map per sensor, in
// order, each titled by its name and with its own points: the primary's has z180 dots, the boom's
// none.
TEST(LiveBrowser, ChromiumDrawsOneCoverageMapPerSensorTitledByItsName) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh)";
  TempDir dir("live-browser-two");
  LiveServer server(ServerOptions{});
  LiveObserver observer(server);
  observer.on_state("idle", "running", "");
  long done = 0;
  for (long p = 0; p < 24; ++p) observer.on_point(test::point_event("initial", p, {test::kAdcs, test::kBoom}, ++done, 48));
  for (long p = 0; p < 6; ++p) observer.on_point(test::point_event("z180", p, {test::kAdcs}, ++done, 48));
  observer.on_state("running", "paused", "paused from the page");
  server.flush(std::chrono::seconds(5));
  ASSERT_EQ(server.stats().inbox_dropped, 0);

  const json page = page_maps(server.port(), dir.path(), "two-page", "paused");
  ASSERT_TRUE(page.is_object()) << "no answer from the page: " << test_support::read_text(dir.path() / "two-page.log");
  ASSERT_EQ(page.value("state", ""), "paused") << "the page never drew the state: " << page.dump();
  ASSERT_EQ(page["maps"].size(), 2u) << page.dump();
  EXPECT_EQ(page["maps"][0]["title"], "adcs");
  EXPECT_EQ(page["maps"][1]["title"], "boom");
  for (const json& m : page["maps"]) {
    EXPECT_TRUE(m["title_shown"].get<bool>()) << m.dump();
    EXPECT_EQ(m["canvases"], 1) << m.dump();
  }
  // Each map's legend counts its own sensor's points.
  EXPECT_EQ(page["maps"][0]["legend"], json({"\u25cf initial (24)", "\u25cf z180 (6)"}));
  EXPECT_EQ(page["maps"][1]["legend"], json({"\u25cf initial (24)"}));
  // The sensor row: each sensor's latest reading with its name and rate.
  ASSERT_EQ(page["sensors"].size(), 2u) << page.dump();
  EXPECT_EQ(page["sensors"][0].get<std::string>().rfind("adcs: (", 0), 0u) << page.dump();
  EXPECT_NE(page["sensors"][0].get<std::string>().find(" uT at 10.0 Hz"), std::string::npos) << page.dump();
  EXPECT_EQ(page["sensors"][1].get<std::string>().rfind("boom: (", 0), 0u) << page.dump();
  EXPECT_NE(page["sensors"][1].get<std::string>().find(" uT at 20.0 Hz"), std::string::npos) << page.dump();

  const auto shot = screenshot(server.port(), dir.path(), "two");
  ASSERT_TRUE(shot) << "no screenshot: " << test_support::read_text(dir.path() / "two.log");
  EXPECT_GT(count(*shot, kBadgePaused, 0, kHeaderRows), 100) << "no paused badge";
  const auto canvases = canvas_rows(*shot);
  ASSERT_GE(canvases.size(), 2u) << "fewer than two canvases on the page";
  const Dots first = dots_in_rows(*shot, canvases[0].first, canvases[0].second);
  const Dots second = dots_in_rows(*shot, canvases[1].first, canvases[1].second);
  EXPECT_GT(first.initial, 24 * 8) << "the primary's map lacks the first sweep";
  EXPECT_GT(first.z180, 6 * 8) << "the primary's map lacks the z180 points";
  EXPECT_GT(second.initial, 24 * 8) << "the second sensor's map lacks the first sweep";
  EXPECT_EQ(second.z180, 0) << "z180 points on the map of the sensor left out before them";
  if (const char* keep = std::getenv("HELMCAL_KEEP_SCREENSHOTS")) {
    fs::create_directories(keep);
    fs::copy_file(dir.path() / "two.png", fs::path(keep) / "two-sensors.png", fs::copy_options::overwrite_existing);
  }
}

}  // namespace
}  // namespace helmcal::live
