#include "gltf_accessor.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "caustics/bake/error.h"

namespace caustics::bake::detail {
namespace {

// Elements an accessor without a bufferView may have (they are all zero but for sparse ones).
constexpr size_t kMaxZeroInitializedCount = size_t(1) << 26;

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

std::string componentTypeName(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "componentType " + std::to_string(componentType);
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "type " + std::to_string(type);
  }
}

std::string vecName(int components) {
  return components == 1 ? "SCALAR" : "VEC" + std::to_string(components);
}

template <class T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // glTF data is little-endian and may be unaligned
  return v;
}

// Raw integer value of an integer component.
uint32_t loadUnsigned(const unsigned char* p, int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load<uint16_t>(p);
    default:
      return load<uint32_t>(p);
  }
}

// glTF 2.0 spec, "Animations" (normalized integers): unsigned c / (2^n - 1); signed max(c /
// (2^(n-1) - 1), -1).
float loadFloatComponent(const unsigned char* p, int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return float(load<uint8_t>(p)) / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return float(load<uint16_t>(p)) / 65535.0f;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(float(load<int8_t>(p)) / 127.0f, -1.0f);
    default:
      return std::max(float(load<int16_t>(p)) / 32767.0f, -1.0f);
  }
}

uint32_t formatOf(int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return normalized ? uint32_t(0) : uint32_t(kFormatFloat);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? uint32_t(kFormatUByteNormalized) : uint32_t(0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? uint32_t(kFormatUShortNormalized) : uint32_t(0);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? uint32_t(kFormatByteNormalized) : uint32_t(0);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? uint32_t(kFormatShortNormalized) : uint32_t(0);
    default:
      return 0;
  }
}

std::string formatList(uint32_t formats) {
  std::string s;
  auto add = [&](uint32_t bit, const char* name) {
    if (!(formats & bit)) return;
    s += s.empty() ? "" : ", ";
    s += name;
  };
  add(kFormatFloat, "FLOAT");
  add(kFormatUByteNormalized, "normalized UNSIGNED_BYTE");
  add(kFormatUShortNormalized, "normalized UNSIGNED_SHORT");
  add(kFormatByteNormalized, "normalized BYTE");
  add(kFormatShortNormalized, "normalized SHORT");
  return s;
}

class AccessorReader {
 public:
  AccessorReader(const AccessorContext& ctx, int index, const std::string& use)
      : m_ctx(ctx), m_object(accessorName(index, use)) {
    if (index < 0 || size_t(index) >= ctx.model.accessors.size()) {
      fail("accessor index out of range (" + std::to_string(ctx.model.accessors.size()) +
           " accessors)");
    }
    m_acc = &ctx.model.accessors[size_t(index)];
    // Vertex and index counts are 32-bit downstream.
    if (m_acc->count == 0 || m_acc->count >= std::numeric_limits<uint32_t>::max()) {
      fail("count " + std::to_string(m_acc->count) + " is outside [1, 2^32 - 1)");
    }
  }

  const tinygltf::Accessor& acc() const { return *m_acc; }

  [[noreturn]] void fail(const std::string& what) const {
    throw BakeError(m_ctx.file, m_object, what);
  }

  // Validates where the accessor's bytes lie (dense view and sparse arrays) before the caller
  // allocates anything sized by `count`: a bogus count must not become a huge allocation.
  void prepare(size_t elementSize) {
    const tinygltf::Accessor& a = *m_acc;
    m_elementSize = elementSize;
    if (a.bufferView >= 0) {
      m_stride = elementSize;
      const tinygltf::BufferView& view = bufferView(a.bufferView, "bufferView");
      if (view.byteStride != 0) {
        if (view.byteStride < elementSize) {
          fail("bufferView " + std::to_string(a.bufferView) + " byteStride " +
               std::to_string(view.byteStride) + " is smaller than the element size " +
               std::to_string(elementSize));
        }
        m_stride = view.byteStride;
      }
      m_dense = locate(a.bufferView, a.byteOffset, a.count, elementSize, m_stride, "data");
    } else if (a.count > kMaxZeroInitializedCount) {
      // Without a bufferView the elements start as zeros (spec, "Sparse Accessors") and no buffer
      // bounds the count; this cap keeps a corrupt count from exhausting memory.
      fail("count " + std::to_string(a.count) + " without a bufferView exceeds " +
           std::to_string(kMaxZeroInitializedCount));
    }
    if (!a.sparse.isSparse) return;
    const auto& s = a.sparse;
    if (s.count < 1 || size_t(s.count) > a.count) {
      fail("sparse.count " + std::to_string(s.count) + " is outside [1, count " +
           std::to_string(a.count) + "]");
    }
    m_indexType = s.indices.componentType;
    if (m_indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        m_indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        m_indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      fail("sparse.indices.componentType " + componentTypeName(m_indexType) +
           " (must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT)");
    }
    const size_t indexSize = size_t(componentSize(m_indexType));
    // Sparse index and value arrays are tightly packed (spec, "Sparse Accessors").
    m_sparseIndices = locate(s.indices.bufferView, size_t(s.indices.byteOffset), size_t(s.count),
                             indexSize, indexSize, "sparse.indices");
    m_sparseValues = locate(s.values.bufferView, size_t(s.values.byteOffset), size_t(s.count),
                            elementSize, elementSize, "sparse.values");
  }

  // Calls decode(elementBytes, elementIndex) for every stored element: the dense bufferView data
  // first (elements without one stay as the caller initialized them: zero), then the sparse
  // substitutions. prepare() must have been called.
  template <class Decode>
  void forEachElement(Decode&& decode) const {
    const tinygltf::Accessor& a = *m_acc;
    if (m_dense) {
      for (size_t i = 0; i < a.count; ++i)
        decode(m_dense + i * m_stride, i);
    }
    if (!a.sparse.isSparse) return;
    const size_t indexSize = size_t(componentSize(m_indexType));
    uint64_t previous = 0;
    for (size_t k = 0; k < size_t(a.sparse.count); ++k) {
      const uint64_t target = loadUnsigned(m_sparseIndices + k * indexSize, m_indexType);
      if (target >= a.count) {
        fail("sparse.indices[" + std::to_string(k) + "] = " + std::to_string(target) +
             " is >= count " + std::to_string(a.count));
      }
      if (k > 0 && target <= previous) {
        fail("sparse.indices are not strictly increasing: [" + std::to_string(k - 1) +
             "] = " + std::to_string(previous) + ", [" + std::to_string(k) +
             "] = " + std::to_string(target));
      }
      previous = target;
      decode(m_sparseValues + k * m_elementSize, size_t(target));
    }
  }

 private:
  const tinygltf::BufferView& bufferView(int index, const char* role) const {
    const auto& views = m_ctx.model.bufferViews;
    if (index < 0 || size_t(index) >= views.size()) {
      fail(std::string(role) + " " + std::to_string(index) + " is out of range (" +
           std::to_string(views.size()) + " bufferViews)");
    }
    return views[size_t(index)];
  }

  // Checks that `count` elements of `elementSize` bytes, `stride` apart from `byteOffset`, lie
  // inside bufferView `viewIndex`, and the view inside its buffer; returns the first element.
  const unsigned char* locate(int viewIndex, size_t byteOffset, size_t count, size_t elementSize,
                              size_t stride, const char* role) const {
    const tinygltf::BufferView& view = bufferView(viewIndex, role);
    const auto& buffers = m_ctx.model.buffers;
    if (view.buffer < 0 || size_t(view.buffer) >= buffers.size()) {
      fail("bufferView " + std::to_string(viewIndex) + " names buffer " +
           std::to_string(view.buffer) + " of " + std::to_string(buffers.size()));
    }
    const tinygltf::Buffer& buffer = buffers[size_t(view.buffer)];
    // 64-bit sums: offsets and lengths are below 2^53 (schema), count * stride below 2^40.
    const uint64_t viewEnd = uint64_t(view.byteOffset) + view.byteLength;
    if (viewEnd > buffer.data.size()) {
      fail("bufferView " + std::to_string(viewIndex) + " spans bytes [" +
           std::to_string(view.byteOffset) + ", " + std::to_string(viewEnd) + ") but buffer " +
           std::to_string(view.buffer) +
           (buffer.uri.empty() || buffer.uri.rfind("data:", 0) == 0 ? ""
                                                                    : " ('" + buffer.uri + "')") +
           " has " + std::to_string(buffer.data.size()) + " bytes");
    }
    const uint64_t end = uint64_t(byteOffset) + uint64_t(stride) * (count - 1) + elementSize;
    if (end > view.byteLength) {
      fail(std::string(role) + " needs bytes [" + std::to_string(byteOffset) + ", " +
           std::to_string(end) + ") of bufferView " + std::to_string(viewIndex) + ", which has " +
           std::to_string(view.byteLength) + " (count " + std::to_string(count) + ", stride " +
           std::to_string(stride) + ")");
    }
    return buffer.data.data() + view.byteOffset + byteOffset;
  }

  const AccessorContext& m_ctx;
  std::string m_object;
  const tinygltf::Accessor* m_acc = nullptr;
  size_t m_elementSize = 0;
  size_t m_stride = 0;
  const unsigned char* m_dense = nullptr;
  int m_indexType = 0;
  const unsigned char* m_sparseIndices = nullptr;
  const unsigned char* m_sparseValues = nullptr;
};

}  // namespace

std::string accessorName(int accessor, const std::string& use) {
  return "accessor " + std::to_string(accessor) + (use.empty() ? "" : " (" + use + ")");
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

std::vector<float> readFloatAccessor(const AccessorContext& ctx, int accessor, int components,
                                     uint32_t allowedFormats, const std::string& use) {
  AccessorReader reader(ctx, accessor, use);
  const tinygltf::Accessor& a = reader.acc();
  if (a.type != (components == 1 ? TINYGLTF_TYPE_SCALAR : components)) {
    reader.fail("type " + typeName(a.type) + ", expected " + vecName(components));
  }
  const uint32_t format = formatOf(a.componentType, a.normalized);
  if (!(format & allowedFormats)) {
    reader.fail("component type " + componentTypeName(a.componentType) +
                (a.normalized ? " (normalized)" : "") + " is not allowed here; expected " +
                formatList(allowedFormats));
  }
  const int componentBytes = componentSize(a.componentType);
  const size_t elementSize = size_t(componentBytes) * size_t(components);
  reader.prepare(elementSize);
  std::vector<float> out(a.count * size_t(components), 0.0f);
  reader.forEachElement([&](const unsigned char* p, size_t i) {
    float* dst = out.data() + i * size_t(components);
    for (int c = 0; c < components; ++c) {
      dst[c] = loadFloatComponent(p + c * componentBytes, a.componentType);
    }
  });
  return out;
}

std::vector<uint32_t> readIndexAccessor(const AccessorContext& ctx, int accessor,
                                        const std::string& use) {
  AccessorReader reader(ctx, accessor, use);
  const tinygltf::Accessor& a = reader.acc();
  if (a.type != TINYGLTF_TYPE_SCALAR) {
    reader.fail("type " + typeName(a.type) + ", expected SCALAR");
  }
  if (a.normalized || (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                       a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                       a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    reader.fail("component type " + componentTypeName(a.componentType) +
                (a.normalized ? " (normalized)" : "") +
                " is not allowed for indices; expected UNSIGNED_BYTE, UNSIGNED_SHORT or "
                "UNSIGNED_INT");
  }
  const size_t size = size_t(componentSize(a.componentType));
  reader.prepare(size);
  std::vector<uint32_t> out(a.count, 0u);
  reader.forEachElement(
      [&](const unsigned char* p, size_t i) { out[i] = loadUnsigned(p, a.componentType); });
  return out;
}

}  // namespace caustics::bake::detail
