// The OBJ frame reader's refusals (Tools/io/obj_io.cc): each names the file
// and the line or face, for an input the file could not code faithfully.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "frame_files.h"
#include "obj_io.h"

namespace dynapack::io {
namespace {

const char kSquare[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void ExpectRefused(const Status& status, const std::vector<std::string>& named) {
  EXPECT_FALSE(status.ok());
  for (const std::string& part : named)
    EXPECT_NE(status.message().find(part), std::string::npos) << status.message() << " lacks " << part;
}

// Two archives unpacked into one scratch folder, one after the other: the
// second's frames are read, not the first's left there.
TEST(FrameArchive, AnotherArchiveInTheSameFolderIsUnpackedAgain) {
  const std::string dir = ::testing::TempDir() + "/archives";
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "/a' '" + dir + "/b'").c_str());
  for (int frames : {2, 3}) {
    const std::string sub = dir + (frames == 2 ? "/a" : "/b");
    for (int f = 0; f < frames; ++f)
      std::ofstream(sub + "/frame" + std::to_string(f) + ".obj") << kSquare << "f 1 2 3\n";
    ASSERT_EQ(0, std::system(("tar -cJf '" + sub + ".tar.xz' -C '" + sub + "' .").c_str()));
  }
  const std::string scratch = dir + "/scratch";
  Result<std::vector<FrameSource>> a = UnpackFrameArchive(dir + "/a.tar.xz", scratch);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a.value().size(), 2u);
  Result<std::vector<FrameSource>> b = UnpackFrameArchive(dir + "/b.tar.xz", scratch);
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b.value().size(), 3u);
  Result<std::vector<FrameSource>> again = UnpackFrameArchive(dir + "/b.tar.xz", scratch);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().size(), 3u);
}

TEST(ObjReader, FaceIndicesOf2To32OrMoreAreRefusedNotWrapped) {
  // 4294967299 is 3 modulo 2^32: read as 32 bits it would be a valid face.
  const std::string path = WriteText("wrap.obj", std::string(kSquare) + "f 2 4 3\nf 1 2 4294967299\n");
  ExpectRefused(ReadObj(path, true).status(), {"wrap.obj", "line 6", "4294967299", "4 vertices"});
  // A later frame is checked as strictly, against the first frame's faces.
  const std::string first = WriteText("wrap_first.obj", std::string(kSquare) + "f 2 4 3\nf 1 2 3\n");
  Result<MeshFrame> f0 = ReadObj(first, true);
  ASSERT_TRUE(f0.ok()) << f0.status().message();
  ExpectRefused(ReadLaterFrame(path, f0.value().triangles).status(), {"wrap.obj", "line 6", "4294967299"});
}

TEST(ObjReader, ALaterFrameWithOtherFacesIsRefusedNamingTheLineAndFace) {
  const std::string first = WriteText("faces_0.obj", std::string(kSquare) + "f 1 2 3\nf 2 4 3\n");
  const std::string same = WriteText("faces_1.obj", std::string(kSquare) + "f 1 2 3\nf 2 4 3\n");
  const std::string reversed = WriteText("faces_2.obj", std::string(kSquare) + "f 1 2 3\nf 2 3 4\n");
  const std::string fewer = WriteText("faces_3.obj", std::string(kSquare) + "f 1 2 3\n");
  const std::string more = WriteText("faces_4.obj", std::string(kSquare) + "f 1 2 3\nf 2 4 3\nf 1 2 4\n");
  Result<MeshFrame> f0 = ReadFrame(first, true);
  ASSERT_TRUE(f0.ok()) << f0.status().message();
  Result<MeshFrame> f1 = ReadLaterFrame(same, f0.value().triangles);
  ASSERT_TRUE(f1.ok()) << f1.status().message();
  EXPECT_TRUE(f1.value().triangles.empty());  // checked, not kept
  EXPECT_EQ(f1.value().xyz, f0.value().xyz);
  ExpectRefused(ReadLaterFrame(reversed, f0.value().triangles).status(),
                {"faces_2.obj", "line 6", "face 1 (f 2 3 4)", "first frame's (f 2 4 3)"});
  ExpectRefused(ReadLaterFrame(fewer, f0.value().triangles).status(), {"faces_3.obj", "1 triangles", "first frame 2"});
  ExpectRefused(ReadLaterFrame(more, f0.value().triangles).status(), {"faces_4.obj", "line 7", "face 2"});
  // The whole animation, as the benchmarks and tests read it.
  ExpectRefused(ReadAnimation({{first, 0}, {same, 1}, {reversed, 2}}).status(), {"faces_2.obj", "line 6"});
}

TEST(ObjReader, AFileWithoutVerticesIsRefused) {
  for (const char* text : {"", "# nothing\n", "f 1 2 3\n"}) {
    const std::string path = WriteText("empty.obj", text);
    ExpectRefused(ReadObj(path, true).status(), {"empty.obj"});
    ExpectRefused(ReadObj(path, false).status(), {"empty.obj"});
  }
}

}  // namespace
}  // namespace dynapack::io
