// The SymPy results embedded in the program (verify/src/symbolic_anchors.hpp)
// are the committed JSON files, byte for byte, and parse.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "symbolic_anchors.hpp"

TEST(SymbolicAnchors, EmbeddedCopyIsTheCommittedFile) {
  std::ifstream in(std::string(NHDIFF_SYMBOLIC_DIR) + "/nh_particle_torus.json");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string& embedded = nhdiff::verify::symbolic_anchor_json("nh_particle_torus");
  EXPECT_EQ(embedded, ss.str());
  const auto j = nlohmann::json::parse(embedded);
  EXPECT_EQ(j.at("anchor").get<std::string>(), "nh_particle_torus");
}

TEST(SymbolicAnchors, UnknownAnchorIsAnError) {
  EXPECT_THROW(nhdiff::verify::symbolic_anchor_json("no_such_anchor"), std::runtime_error);
}
