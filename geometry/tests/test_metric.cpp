#include <gtest/gtest.h>
#include "nhdiff/geometry/autodiff.hpp"
TEST(Autodiff, Placeholder2) { SUCCEED(); }
