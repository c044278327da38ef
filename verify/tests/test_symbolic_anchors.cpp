// The SymPy results embedded in the program (verify/src/symbolic_anchors.hpp)
// are the committed JSON files, byte for byte, and parse.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "symbolic_anchors.hpp"

// Every embedded anchor (issue 22 item 7: the list is the one CMake embeds,
// NHDIFF_EMBEDDED_ANCHORS in verify/CMakeLists.txt).
TEST(SymbolicAnchors, EveryEmbeddedCopyIsTheCommittedFile) {
  const char* names[] = {NHDIFF_EMBEDDED_ANCHOR_NAMES};
  ASSERT_GE(sizeof(names) / sizeof(names[0]), 4u);
  for (const char* name : names) {
    std::ifstream in(std::string(NHDIFF_SYMBOLIC_DIR) + "/" + name + ".json", std::ios::binary);
    ASSERT_TRUE(in.good()) << name;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string& embedded = nhdiff::verify::symbolic_anchor_json(name);
    EXPECT_EQ(embedded, ss.str()) << name << ": the embedded copy differs from the committed file";
    const auto j = nlohmann::json::parse(embedded);
    EXPECT_EQ(j.at("anchor").get<std::string>(), name);
  }
}

TEST(SymbolicAnchors, UnknownAnchorIsAnError) {
  EXPECT_THROW(nhdiff::verify::symbolic_anchor_json("no_such_anchor"), std::runtime_error);
}
