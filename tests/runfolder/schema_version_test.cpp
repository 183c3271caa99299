// schema_version: written in every file; absent (files from before it existed) reads as 1; a newer
// one is refused with a message that says what to do.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "runfolder/calibration_file.hpp"
#include "sample_files.hpp"

namespace helmcal::runfolder {
namespace {

using nlohmann::json;

TEST(SchemaVersion, EveryFileWritesIt) {
  EXPECT_EQ(json(test::sample_earth_field())["schema_version"], kSchemaVersion);
  EXPECT_EQ(json(test::sample_combine())["schema_version"], kSchemaVersion);
  EXPECT_EQ(json(test::sample_run())["schema_version"], kSchemaVersion);
  EXPECT_EQ(json(test::sample_self_test())["schema_version"], kSchemaVersion);
  EXPECT_EQ(json::parse(runfolder::calibration_json_text({}))["schema_version"], kSchemaVersion);
}

TEST(SchemaVersion, AFileFromBeforeTheKeyReadsAsVersionOne) {
  json j = test::sample_run();
  j.erase("schema_version");
  const RunFile f = j.get<RunFile>();
  EXPECT_EQ(f.schema_version, 1);
  EXPECT_EQ(f.metadata.satellite, "skCUBE");
}

TEST(SchemaVersion, ANewerFileIsRefusedSayingWhatToDo) {
  json j = test::sample_earth_field();
  j["schema_version"] = EarthFieldFile::kSchemaWithMonitor + 1;
  try {
    (void)j.get<EarthFieldFile>();
    FAIL() << "a newer schema_version was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("earth_field.json: schema_version 3 is newer"), std::string::npos) << what;
    EXPECT_NE(what.find("newer one"), std::string::npos) << what;
  }
  j["schema_version"] = "one";
  EXPECT_THROW((void)j.get<EarthFieldFile>(), InputError);
}

}  // namespace
}  // namespace helmcal::runfolder
