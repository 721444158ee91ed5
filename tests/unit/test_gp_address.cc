// Data-root addresses and the confinement rule (lib/gp/address.cc).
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

namespace {

std::string join(const std::vector<std::string>& levels) {
	std::string out;
	for (const std::string& l : levels) out += (out.empty() ? "" : "/") + l;
	return out;
}

}  // namespace

TEST(Address, AgreesWithTheSharedTable) {
	std::ifstream in("tests/fixtures/addresses.txt");
	ASSERT_TRUE(in) << "run from the top of the source tree";
	std::string line;
	int rows = 0;
	while (std::getline(in, line)) {
		if (line.empty() || line[0] == '#') continue;
		size_t tab = line.find('\t');
		ASSERT_NE(tab, std::string::npos) << line;
		std::string text = line.substr(0, tab), want = line.substr(tab + 1), got;
		try {
			got = join(parse_address(text));
		} catch (const AddressError& e) {
			got = std::string("error: ") + e.what();
			std::string prefix = "error: address \"" + text + "\": ";
			ASSERT_EQ(got.compare(0, prefix.size(), prefix), 0) << got;
			got = "error: " + got.substr(prefix.size());
		}
		EXPECT_EQ(got, want) << "address " << text;
		rows++;
	}
	EXPECT_GT(rows, 20);
}

TEST(Address, FormatsTheJoinedCharacterAndBatch) {
	auto l = parse_address("motion:dev:evolution:biped.batch-001:run-003");
	EXPECT_EQ(format_address(l), "motion:dev:evolution:biped.batch-001:run-003");
	EXPECT_EQ(format_address(visualisation_address(l, "ghost", "png")),
	          "motion:dev:visualisation:biped.batch-001:run-003:ghost:png");
	EXPECT_TRUE(looks_like_address("a:b"));
	EXPECT_FALSE(looks_like_address("./a:b"));
	EXPECT_FALSE(looks_like_address("run.png"));
}

TEST(Address, ResolvesUnderTheDataRoot) {
	DataRoot root("root");
	auto levels = parse_address("j:s:evolution:c.batch-001:run-002");
	std::string path = address_path(levels);
	EXPECT_EQ(path, root.dir + "/j/s/evolution/c/batch-001/run-002");
	fs::create_directories(path);
	auto back = address_of_path(path);
	ASSERT_TRUE(back.has_value());
	EXPECT_EQ(*back, levels);
	EXPECT_FALSE(address_of_path("/tmp").has_value());
}

TEST(Address, DefaultRootIsInHome) {
	unsetenv("GP_DATA_ROOT");
	std::string saved = std::getenv("HOME") ? std::getenv("HOME") : "";
	setenv("HOME", "/some/home", 1);
	EXPECT_EQ(data_root(), "/some/home/gp-data");
	// Without HOME, the account's home directory, as the Python tools do.
	unsetenv("HOME");
	const passwd* entry = getpwuid(getuid());
	ASSERT_NE(entry, nullptr);
	EXPECT_EQ(data_root(), (fs::path(entry->pw_dir) / "gp-data").lexically_normal().string());
	if (!saved.empty()) setenv("HOME", saved.c_str(), 1);
}

TEST(Confine, FollowsLinksThatStayInside) {
	DataRoot root("inside");
	fs::create_directories(root.dir + "/j/s/evolution");
	fs::create_directory_symlink(root.dir + "/j/s", root.dir + "/j/t");
	EXPECT_EQ(confine(root.dir, "j/t/evolution"), root.dir + "/j/s/evolution");
	EXPECT_EQ(confine(root.dir, "j/s/not/yet"), root.dir + "/j/s/not/yet");
	EXPECT_EQ(confine(root.dir, root.dir), root.dir);
	EXPECT_EQ(confine_path(root.dir + "/j/t"), root.dir + "/j/s");
	EXPECT_EQ(confine_path("/"), "/") << "paths outside the root are the caller's own";
}

TEST(Confine, RefusesALinkLeadingOut) {
	DataRoot root("outside");
	std::string elsewhere = root.dir + "-elsewhere";
	fs::create_directories(elsewhere);
	fs::create_directories(root.dir + "/j/s/evolution");
	std::string link = root.dir + "/j/s/evolution/biped";
	fs::create_directory_symlink(elsewhere, link);
	try {
		confine(root.dir, link + "/batch-001");
		ADD_FAILURE() << "no refusal";
	} catch (const OutsideRootError& e) {
		EXPECT_EQ(std::string(e.what()), "address \"j:s:evolution:biped.batch-001\": symbolic link " + link +
		                                     " leads outside the data root (to " + elsewhere + ")");
	}
	EXPECT_THROW(confine_path(link), OutsideRootError);
	EXPECT_THROW(confine(root.dir, elsewhere), OutsideRootError);
	fs::remove_all(elsewhere);
}
