// The arguments of `fix ID group sph/ale ...` (liggghts_fix/src/fix_arguments.hpp): each
// keyword becomes the scene override it stands for, bad words are named in the message.
#include <gtest/gtest.h>

#include "fix_arguments.hpp"

using liggghts_sph::FixArgumentError;
using liggghts_sph::parse_fix_arguments;

namespace {
std::string error_of(const std::vector<std::string>& args) {
  try {
    parse_fix_arguments(args);
  } catch (const FixArgumentError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FixArguments, KeywordsBecomeSceneOverrides) {
  const auto s = parse_fix_arguments({"scene", "water.toml", "dx", "0.02", "c0", "25", "order", "1",
                                      "set", "numerics.cfl=0.4", "block", "0", "1", "0", "0.5", "-1", "1",
                                      "wall", "bottom", "wall_flip", "side", "every", "4", "out", "o",
                                      "output_every", "100"});
  EXPECT_EQ(s.scene_file, "water.toml");
  const std::vector<std::string> expected = {"numerics.dx=0.02", "fluid.c0=25", "numerics.order=1",
                                             "numerics.cfl=0.4"};
  EXPECT_EQ(s.overrides, expected);
  ASSERT_EQ(s.blocks.size(), 1u);
  EXPECT_EQ(s.blocks[0][3], 0.5);
  ASSERT_EQ(s.walls.size(), 2u);
  EXPECT_FALSE(s.walls[0].flip);
  EXPECT_TRUE(s.walls[1].flip);
  EXPECT_EQ(s.every, 4);
  EXPECT_EQ(s.out_dir, "o");
  EXPECT_EQ(s.output_every, 100);
}

TEST(FixArguments, DefaultsAreDocumented) {
  const auto s = parse_fix_arguments({"block", "0", "1", "0", "1", "0", "1"});
  EXPECT_EQ(s.every, 1);
  EXPECT_EQ(s.out_dir, "sph_ale");
  EXPECT_EQ(s.output_every, 0);
  EXPECT_TRUE(s.scene_file.empty());
}

TEST(FixArguments, BadInputNamesKeywordAndValue) {
  EXPECT_NE(error_of({"dx"}).find("'dx' needs a value"), std::string::npos);
  EXPECT_NE(error_of({"dx", "abc"}).find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of({"every", "0"}).find("keyword 'every': 0 must be >= 1"), std::string::npos);
  EXPECT_NE(error_of({"every", "1.5"}).find("'1.5' is not an integer"), std::string::npos);
  EXPECT_NE(error_of({"order", "x"}).find("keyword 'order'"), std::string::npos);
  EXPECT_NE(error_of({"bogus", "1"}).find("unknown keyword 'bogus'"), std::string::npos);
  EXPECT_NE(error_of({"set", "numerics.dx"}).find("not KEY=VALUE"), std::string::npos);
  EXPECT_NE(error_of({"block", "0", "1", "0.5", "0.2", "0", "1"}).find("yhi must be greater than ylo"),
            std::string::npos);
  EXPECT_NE(error_of({"wall", "m", "wall", "m"}).find("mesh 'm' named twice"), std::string::npos);
  EXPECT_NE(error_of({"scene", "a", "scene", "b"}).find("'scene' given twice"), std::string::npos);
}
