// write_import_worlds DIR: writes the imported test worlds of docs/terrain.md into DIR, as the
// files a user would import, and the scenarios that go with them (start stance, goal):
//   stairs.png + stairs.yaml   16-bit height map of the stairs world and its sidecar
//   stairs-cloud.ply           noisy depth-camera cloud of the stairs world (binary PLY)
//   spacious.stl               Spacious as closed boxes (binary STL)
//   stairs-world.yaml          the stairs world as a scenario (patches, start, goal)
// e.g. write_import_worlds /tmp/w && wos import cloud /tmp/w/stairs-cloud.ply -o /tmp/w/c.json
//      --snap-levels && wos plan /tmp/w/stairs-world.yaml --map /tmp/w/c.json -o plan.json
#include <fstream>
#include <iostream>

#include "import_worlds.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_import_worlds DIR\n";
    return 1;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  const char* data = std::getenv("WOS_DATA_DIR");
  const std::string spacious =
      std::string(data ? data : WOS_SOURCE_DIR "/data") + "/scenarios/spacious.yaml";
  std::cout << wos::itest::writeStairsHeightmap(dir).string() << "\n"
            << wos::itest::writeStairsPly(dir).string() << "\n"
            << wos::itest::writeSpaciousStl(dir, spacious).string() << "\n";
  std::ofstream(dir / "stairs-world.yaml") << wos::toYaml(wos::itest::stairsWorld());
  std::cout << (dir / "stairs-world.yaml").string() << "\n";
  return 0;
}
