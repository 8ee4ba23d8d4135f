// Test helpers for the package format: sample packages, and byte surgery on encoded packages
// (patch a field, then re-seal the checksums so the reader's deeper validation is reached).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "caustics/formats/package.h"

namespace caustics::formats::testing {

// Every section non-empty and every enum value used; a few KB encoded. Valid for decodePackage.
Package makeRichPackage();
// Every vector empty (still one section of each type, with count 0). Valid.
Package makeEmptyPackage();

// The AS instance the baker makes for instances[i] (mesh index as reference).
AsInstanceRecord asInstanceFor(const InstanceRecord& instance, uint32_t index, uint8_t mask);

struct SectionSpan {
  uint64_t offset = 0;
  uint64_t size = 0;
};
// Where section `type` is in a well-formed encoding; throws std::runtime_error when not found.
SectionSpan findSection(std::span<const uint8_t> bytes, SectionType type);

// Recomputes every in-bounds section checksum in the table, then the table checksum. Never reads
// out of bounds on any input (the fuzzer calls it); returns false when there is no readable table.
bool resealChecksums(std::vector<uint8_t>& bytes);

// Little-endian patches at an absolute offset (bounds-checked: throws std::out_of_range).
void putU8(std::vector<uint8_t>& bytes, uint64_t offset, uint8_t v);
void putU32(std::vector<uint8_t>& bytes, uint64_t offset, uint32_t v);
void putU64(std::vector<uint8_t>& bytes, uint64_t offset, uint64_t v);
void putF32(std::vector<uint8_t>& bytes, uint64_t offset, float v);
uint32_t getU32(std::span<const uint8_t> bytes, uint64_t offset);
uint64_t getU64(std::span<const uint8_t> bytes, uint64_t offset);

}  // namespace caustics::formats::testing
