// Writing and reading images (lib/render/image.cc).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "render/image.hpp"

using namespace render;
namespace fs = std::filesystem;

TEST(RenderImage, MetadataReadsBack) {
	Image img(8, 4, {10, 20, 30});
	std::string path = (fs::temp_directory_path() / ("render-meta-" + std::to_string(getpid()) + ".png")).string();
	write_image(path, img, {{"ImageDescription", "ghosted motion"}, {"gp:id", "g3.i17"}, {"gp:fitness", "4.31"},
	                        {"gp:seed", "7"}, {"Software", "ghost-render (gp toolkit) " GP_VERSION}});
	ImageMetadata meta;
	Image back = read_image(path, &meta);
	std::remove(path.c_str());
	EXPECT_EQ(back.width, 8);
	EXPECT_EQ(back.pixels, img.pixels);
	auto value = [&](const std::string& key) {
		for (auto& [k, v] : meta)
			if (k == key) return v;
		return std::string("(missing)");
	};
	EXPECT_EQ(value("gp:id"), "g3.i17");
	EXPECT_EQ(value("gp:fitness"), "4.31");
	EXPECT_EQ(value("gp:seed"), "7");
	EXPECT_EQ(value("ImageDescription"), "ghosted motion");
	EXPECT_EQ(value("Software"), "ghost-render (gp toolkit) " GP_VERSION);
}

TEST(RenderImage, UnknownExtensionIsAnError) {
	Image img(2, 2);
	EXPECT_THROW(write_image("/tmp/render-test.nosuchformat", img, {}), std::runtime_error);
	EXPECT_THROW(write_image("/nonexistent-dir/x.png", img, {}), std::runtime_error);
}
