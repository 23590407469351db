#include <gtest/gtest.h>
#include "intrudermd/contact_law.hpp"
TEST(Smoke, Builds) { EXPECT_GT(imd::ContactLaw{}.normal_force(1.05), 0.0); }
