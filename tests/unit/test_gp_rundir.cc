// The run layout (lib/gp/rundir.cc): where a run keeps its files.
#include <gtest/gtest.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gp/address.hpp"
#include "gp/rundir.hpp"
#include "gp/sexpr.hpp"
#include "gp_fixture.hpp"

using namespace gp;
namespace fs = std::filesystem;


TEST(RunLayout, GenerationFilesAreNumberedByDigitsOnly) {
	EXPECT_EQ(generation_file(7), "syntax/text/gen-007.sx");
	EXPECT_EQ(generation_file(1234), "syntax/text/gen-1234.sx");
	EXPECT_EQ(generation_of("gen-007.sx"), 7);
	EXPECT_EQ(generation_of("gen-1234.sx"), 1234);
	for (const char* other : {"gen-.sx", "gen-x1.sx", "gen-+5.sx", "gen- 5.sx", "gen-5.sxx", "gen-5.sx~", "population.sx"})
		EXPECT_EQ(generation_of(other), 0) << other;
	EXPECT_EQ(run_file("population"), "syntax/text/population.sx");
	EXPECT_EQ(run_file("config"), "raw/text/config.cfg");
	EXPECT_THROW(run_file("nothing"), std::out_of_range);
}

TEST(RunLayout, LastGenerationFileSkipsOtherNames) {
	DataRoot root("last");
	fs::create_directories(root.dir + "/run/syntax/text");
	for (const char* f : {"gen-001.sx", "gen-012.sx", "gen-x99.sx", "gen-100.sx.tmp", "population.sx"})
		std::ofstream(root.dir + "/run/syntax/text/" + f) << "\n";
	auto last = last_generation_file(root.dir + "/run");
	EXPECT_EQ(last.second, 12);
	EXPECT_EQ(last.first, root.dir + "/run/syntax/text/gen-012.sx");
	EXPECT_THROW(last_generation_file(root.dir + "/none"), std::runtime_error);
}
