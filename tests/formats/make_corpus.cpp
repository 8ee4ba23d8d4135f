// Writes the package fuzzer's seed corpus: small valid packages (valid_*) and packages broken in
// one specific way each (broken_*), a few KB at most; optionally also hand-made adversarial inputs
// for tests/formats/regressions/ (inputs a careless reader would crash, hang or over-allocate on).
// Usage: formats_make_corpus <corpus dir> [<regressions dir>].
// Regenerate after every format change (tests/formats/corpus_test.cpp fails until then).
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace {

using namespace caustics::formats;
namespace fs = std::filesystem;

// One of each record, the smallest package that reaches every cross-reference check.
Package makeSinglePackage() {
  Package rich = testing::makeRichPackage();
  Package p;
  p.source = rich.source;
  p.source.files.resize(1);
  p.source.combinedHash = combinedSourceHash(p.source.files);
  p.materials = {rich.materials[1]};
  p.lights = {rich.lights[1]};
  p.textureArrays = {{64, 1}};
  LightViewRecord view = rich.lightViews[1];
  view.light = 0;
  view.resolution = 64;
  view.layer = 0;
  view.instances = {0};
  p.lightViews = {view};
  p.specularInstances = {rich.specularInstances[0]};
  p.instances = {rich.instances[0]};
  p.asInstances = {rich.asInstances[0]};
  MeshRecord mesh = rich.meshes[0];
  mesh.geometries.resize(1);
  mesh.geometries[0].material = 0;
  p.meshes = {mesh};
  p.vertices.assign(rich.vertices.begin(), rich.vertices.begin() + 4);
  p.indices.assign(rich.indices.begin(), rich.indices.begin() + 6);
  p.cameras = {rich.cameras[0]};
  return p;
}

std::vector<uint8_t> resealed(std::vector<uint8_t> bytes) {
  testing::resealChecksums(bytes);
  return bytes;
}

using Put = std::function<void(const std::string&, const std::vector<uint8_t>&)>;

void writeRegressions(const Package& single, const Put& put) {
  // 200 geometries that all claim the whole index range: without the disjoint-range rule the
  // per-index check would be quadratic (geometries x indices; at the 16 KiB fuzz limit that is
  // still only 10^5 steps, but at a real package's size it is hours).
  Package p = single;
  p.indices.assign(600, 0);
  GeometryRecord g = p.meshes[0].geometries[0];
  g.firstIndex = 0;
  g.indexCount = 600;
  p.meshes[0].geometries.assign(200, g);
  std::vector<uint8_t> b = encodePackage(p);
  put("broken_quadratic_index_ranges.cbk", b);

  const std::vector<uint8_t> good = encodePackage(single);
  b = good;
  testing::putU32(b, 12, 0xFFFFFFFFu);  // section count: 2^32 entries would overflow 32-bit math
  put("broken_section_count_max.cbk", b);

  b = good;
  // offset + size wraps around 2^64 and lands inside the file.
  const uint64_t entry = kHeaderBytes + 9 * kSectionEntryBytes;
  testing::putU64(b, entry + 16, ~uint64_t(0) - testing::getU64(b, entry + 8) + 9);
  put("broken_section_size_wraps.cbk", resealed(b));

  b = good;
  // Light view 0's specular-instance count: a nested count, 2^32 - 1.
  const uint64_t views = testing::findSection(b, SectionType::LightViews).offset;
  testing::putU32(b, views + 4 + 4 + 1 + 128 + 16, 0xFFFFFFFFu);
  put("broken_nested_huge_count.cbk", resealed(b));

  put("broken_empty_file.cbk", {});
  put("broken_header_only.cbk", std::vector<uint8_t>(good.begin(), good.begin() + kHeaderBytes));
}

// Writes into `dir`, printing each file's size.
Put writerFor(const fs::path& dir) {
  fs::create_directories(dir);
  return [dir](const std::string& name, const std::vector<uint8_t>& bytes) {
    writeFileAtomic(dir / name, bytes);
    std::printf("%-48s %6zu bytes\n", (dir.filename() / name).string().c_str(), bytes.size());
  };
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s <corpus dir> [<regressions dir>]\n", argv[0]);
    return 2;
  }
  try {
    const Put put = writerFor(argv[1]);

    const Package rich = testing::makeRichPackage();
    const Package single = makeSinglePackage();
    const std::vector<uint8_t> richBytes = encodePackage(rich);
    const std::vector<uint8_t> singleBytes = encodePackage(single);
    decodePackage(singleBytes, "valid_single.cbk");  // the generator's own sanity check
    put("valid_rich.cbk", richBytes);
    put("valid_single.cbk", singleBytes);
    put("valid_empty.cbk", encodePackage(testing::makeEmptyPackage()));

    std::vector<uint8_t> b = singleBytes;
    b.resize(b.size() - 37);
    put("broken_truncated.cbk", b);

    b = singleBytes;
    b[0] = 'X';
    put("broken_magic.cbk", b);

    b = singleBytes;
    testing::putU32(b, 8, kFormatVersion + 1);
    put("broken_version.cbk", b);

    b = singleBytes;
    b[testing::findSection(b, SectionType::Vertices).offset + 9] ^= 0x10;
    put("broken_checksum.cbk", b);

    Package p = single;
    p.vertices[2].normal[1] = std::numeric_limits<float>::quiet_NaN();
    put("broken_nan.cbk", encodePackage(p));

    p = single;
    p.lights[0].type = static_cast<LightType>(9);
    put("broken_enum.cbk", encodePackage(p));

    p = single;  // an area light whose emitter geometry its instance's mesh lacks
    p.lights[0].type = LightType::Area;
    p.lights[0].emitterGeometry = 1;
    p.lights[0].area = 1.0f;
    put("broken_area_emitter.cbk", encodePackage(p));

    p = single;  // version 3: an alpha mode the reader does not know
    p.materials[0].params.alphaMode = static_cast<AlphaMode>(3);
    put("broken_alpha_mode.cbk", encodePackage(p));

    p = single;  // version 3: a non-finite texture transform
    p.materials[0].params.textureTransforms[kSlotTransmission].scale[0] =
        std::numeric_limits<float>::infinity();
    put("broken_texture_transform.cbk", encodePackage(p));

    p = single;
    p.environment.image = "/sky.hdr";
    put("broken_environment_path.cbk", encodePackage(p));

    p = single;
    p.indices[4] = 4;
    put("broken_index.cbk", encodePackage(p));

    p = single;
    p.lightViews[0].layer = 1;
    put("broken_view_layer.cbk", encodePackage(p));

    b = singleBytes;
    testing::putU32(b, testing::findSection(b, SectionType::Indices).offset, 0x7FFFFFFFu);
    put("broken_huge_count.cbk", resealed(b));

    b = singleBytes;
    const uint64_t lights = testing::findSection(b, SectionType::Lights).offset;
    // light 0 "spot": culled, after name, type, color, 4 floats, position, direction and the
    // 21 bytes of angularDiameter, emitterInstance, emitterGeometry, area, radius, twoSided.
    testing::putU8(b, lights + 4 + 4 + 4 + 1 + 12 + 16 + 24 + 21, 7);
    put("broken_bool.cbk", resealed(b));

    b = singleBytes;
    testing::putU64(b, kHeaderBytes + 3 * kSectionEntryBytes + 8,
                    testing::getU64(b, kHeaderBytes + 2 * kSectionEntryBytes + 8));
    put("broken_overlap.cbk", resealed(b));
    if (argc == 3) writeRegressions(single, writerFor(argv[2]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "formats_make_corpus: %s\n", e.what());
    return 1;
  }
  return 0;
}
