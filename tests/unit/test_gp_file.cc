// Files written whole or not at all (lib/gp/file.cc).
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gp/file.hpp"

namespace {

struct FileTest : ::testing::Test {
	std::string dir;
	void SetUp() override {
		char name[] = "/tmp/gp-file-test-XXXXXX";
		ASSERT_NE(mkdtemp(name), nullptr);
		dir = name;
	}
	void TearDown() override { std::system(("rm -rf '" + dir + "'").c_str()); }

	std::vector<std::string> names() const {
		std::vector<std::string> out;
		DIR* d = opendir(dir.c_str());
		while (dirent* e = readdir(d))
			if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
		closedir(d);
		return out;
	}
	std::string contents(const std::string& path) const {
		std::ifstream in(path);
		std::stringstream s;
		s << in.rdbuf();
		return s.str();
	}
};

}  // namespace

TEST_F(FileTest, WritesTheTextAndLeavesNoTemporary) {
	std::string path = dir + "/motion.gp.txt";
	gp::write_file(path, "one\n");
	gp::write_file(path, "two\n");
	EXPECT_EQ(contents(path), "two\n");
	EXPECT_EQ(names(), std::vector<std::string>{"motion.gp.txt"});
}

TEST_F(FileTest, TheTemporaryIsBesideTheFileWithItsExtension) {
	std::string seen;
	gp::write_atomically(dir + "/frame.png", [&](const std::string& tmp) {
		seen = tmp;
		std::ofstream(tmp) << "x";
	});
	EXPECT_EQ(seen, dir + "/.frame.tmp" + std::to_string(getpid()) + ".png");
	EXPECT_EQ(contents(dir + "/frame.png"), "x");
}

TEST_F(FileTest, AFailedFillKeepsTheOldFileAndRemovesTheTemporary) {
	std::string path = dir + "/best.sx";
	gp::write_file(path, "old\n");
	EXPECT_THROW(gp::write_atomically(path,
	                                  [&](const std::string& tmp) {
		                                  std::ofstream(tmp) << "half";
		                                  throw std::runtime_error("stopped");
	                                  }),
	             std::runtime_error);
	EXPECT_EQ(contents(path), "old\n");
	EXPECT_EQ(names(), std::vector<std::string>{"best.sx"});
}

TEST_F(FileTest, ErrorsNameTheFile) {
	std::string path = dir + "/no/such/dir/x.txt";
	try {
		gp::write_file(path, "x");
		FAIL() << "no error";
	} catch (const std::runtime_error& e) {
		EXPECT_EQ(std::string(e.what()), path + ": No such file or directory");
	}
	// A rename onto a directory fails after the temporary was written.
	std::system(("mkdir '" + dir + "/taken'").c_str());
	EXPECT_THROW(gp::write_file(dir + "/taken", "x"), std::runtime_error);
	EXPECT_EQ(names(), std::vector<std::string>{"taken"});
}
