// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Entries set over a parameter file (`cfm run --set`, the calibration's runs): the
// path splits at '/' but not inside a unit's brackets, the file's own line is
// replaced (a continued statement's lines too), a missing entry is added to its
// subsection, a missing subsection is appended, and a wrong name is refused with
// the entry named, as in the file itself.
#include <cfm/io/scene.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace cfm;

namespace
{
  const std::string disc = CFM_SOURCE_DIR "/prm/brazilian_disc.prm";
  const std::string out  = (std::filesystem::temp_directory_path() / "cfm-settings-test").string();
} // namespace

TEST(Settings, PathSplitsAtSlashesOutsideBrackets)
{
  const auto s = io::parse_setting(" Tool top_platen / Velocity y [m/s] = -0.1 * min(t / 2e-4, 1) ");
  ASSERT_EQ(s.path.size(), 1u);
  EXPECT_EQ(s.path[0], "Tool top_platen");
  EXPECT_EQ(s.entry, "Velocity y [m/s]");
  EXPECT_EQ(s.value, "-0.1 * min(t / 2e-4, 1)"); // '/' and '=' in the value stay
  const auto top = io::parse_setting("Contact = true");
  EXPECT_TRUE(top.path.empty());
  EXPECT_EQ(top.entry, "Contact");
}

TEST(Settings, MalformedSettingsNameTheFormExpected)
{
  for (const char *bad : {"Simulation/End time [s]", "/End time [s] = 1", "Simulation/ = 1",
                          "Simulation//End time [s] = 1"})
    {
      try
        {
          io::parse_setting(bad);
          ADD_FAILURE() << "accepted: " << bad;
        }
      catch (const io::InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("expected 'Subsection/Entry = value'"), std::string::npos)
            << e.what();
        }
    }
}

TEST(Settings, ReplacesInsertsAndAppends)
{
  const std::string text = "subsection A\n"
                           "  set x = 1   # a comment\n"
                           "  set long = 1, \\\n"
                           "             2\n"
                           "  subsection B\n"
                           "    set y = 2\n"
                           "  end\n"
                           "end\n";
  const auto result = io::apply_settings(text, {io::parse_setting("A/x = 10"),
                                                io::parse_setting("A/long = 3"),
                                                io::parse_setting("A/B/z = 4"),
                                                io::parse_setting("C/D/w = 5")});
  EXPECT_NE(result.find("  set x = 10\n"), std::string::npos) << result;
  EXPECT_EQ(result.find("set x = 1 "), std::string::npos) << result;
  EXPECT_NE(result.find("  set long = 3\n"), std::string::npos) << result;
  EXPECT_EQ(result.find("             2"), std::string::npos) << result; // the continued line is gone
  EXPECT_NE(result.find("  subsection B\n    set z = 4\n"), std::string::npos) << result;
  EXPECT_NE(result.find("subsection C\n  subsection D\n    set w = 5\n  end\nend\n"), std::string::npos)
    << result;
}

TEST(Settings, TwoSettingsOfANewSubsectionShareOneBlock)
{
  // Two --set into a subsection the file lacks: one appended block (a second
  // block would be refused as the subsection given twice).
  const auto result = io::apply_settings("subsection A\n  set x = 1\nend\n",
                                         {io::parse_setting("Q/a = 1"), io::parse_setting("A/x = 2"),
                                          io::parse_setting("Q/b = 2")});
  EXPECT_NE(result.find("subsection Q\n  set a = 1\n  set b = 2\nend\n"), std::string::npos) << result;
  EXPECT_EQ(result.find("subsection Q"), result.rfind("subsection Q")) << result;
}

TEST(Settings, ASceneReadsTheSetValues)
{
  const auto scene = io::read_scene(disc, out, {io::parse_setting("Interface rock-rock/Cohesion [MPa] = 50"),
                                                io::parse_setting("Mesh/Mesh seed = 7")});
  EXPECT_EQ(scene.mesh_seed, 7u);
  const auto at = scene.used_parameters.find("set Cohesion [MPa]");
  ASSERT_NE(at, std::string::npos);
  const auto line = scene.used_parameters.substr(at, scene.used_parameters.find('\n', at) - at);
  EXPECT_NE(line.find("= 50"), std::string::npos) << line;
  // The file itself is unchanged: read again without settings.
  EXPECT_EQ(io::read_scene(disc, out).mesh_seed, 1u);
}

TEST(Settings, AWrongNameIsRefusedWithTheEntry)
{
  try
    {
      io::read_scene(disc, out, {io::parse_setting("Interface rock-rock/Cohesion [GPa] = 50")});
      ADD_FAILURE() << "an unknown entry was accepted";
    }
  catch (const io::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Cohesion [GPa]"), std::string::npos) << e.what();
    }
}

// What a restart compares (io::parameter_differences): the scene as used at the
// checkpoint against the scene now, entry by entry of deal.II's PRM listing; the
// allowed entries (End time) pass, a unit's '/' does not split the entry, an entry
// only one side lists is named as absent.
TEST(Settings, ARestartNamesTheEntriesThatDiffer)
{
  const auto before = io::read_scene(disc, out).used_parameters;
  const auto same   = io::read_scene(disc, out, {io::parse_setting("Simulation/End time [s] = 1")}).used_parameters;
  EXPECT_TRUE(io::parameter_differences(before, same, {"Simulation/End time [s]"}).empty());
  const auto one = io::parameter_differences(before, same, {});
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NE(one[0].find("subsection 'Simulation', entry 'End time [s]': '"), std::string::npos) << one[0];
  EXPECT_NE(one[0].find("' at the checkpoint, '1' now"), std::string::npos) << one[0];
  const auto dense = io::read_scene(disc, out, {io::parse_setting("Region rock/Density [kg/m^3] = 2700")})
                       .used_parameters;
  const auto two = io::parameter_differences(before, dense, {"Simulation/End time [s]"});
  ASSERT_EQ(two.size(), 1u);
  EXPECT_NE(two[0].find("subsection 'Region rock', entry 'Density [kg/m^3]'"), std::string::npos) << two[0];
  const auto gauge = io::parameter_differences(before, before + "subsection Probe gauge\n  set Points = 1, 2\nend\n", {});
  ASSERT_EQ(gauge.size(), 1u);
  EXPECT_NE(gauge[0].find("entry 'Points': (absent) at the checkpoint, '1, 2' now"), std::string::npos) << gauge[0];
}
