#pragma once
// PNG files made byte by byte for the scenario tests (zlib for the data stream and the CRCs):
// a large blank one, cheap to write, and one whose chunks are well formed (lengths, CRCs) but
// whose compressed image data is not.
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace marblebot_test {

inline void appendBigEndian32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xFF);
}

inline void appendChunk(std::string& out, const std::string& type, const std::string& data) {
  appendBigEndian32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  out += body;
  appendBigEndian32(
      out, static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                            static_cast<uInt>(body.size()))));
}

/// Signature, IHDR (grey, `bit_depth`), one IDAT holding `idat`, IEND.
inline void writePng(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height,
                     int bit_depth, const std::string& idat) {
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string header;
  appendBigEndian32(header, width);
  appendBigEndian32(header, height);
  header += static_cast<char>(bit_depth);
  header += std::string("\0\0\0\0", 4);  // grey, deflate, no filter method, no interlace
  appendChunk(png, "IHDR", header);
  appendChunk(png, "IDAT", idat);
  appendChunk(png, "IEND", "");
  std::ofstream(path, std::ios::binary) << png;
}

/// A white 1-bit PNG of width x height pixels (20000 x 20000 is about 50 kB).
inline void writeBlankPng(const std::filesystem::path& path, std::uint32_t width,
                          std::uint32_t height) {
  const std::size_t row_bytes = 1 + (width + 7) / 8;  // filter byte, then the bits
  std::vector<unsigned char> raw(row_bytes * height, 0xFF);
  for (std::size_t r = 0; r < height; ++r) raw[r * row_bytes] = 0;  // filter: none
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string idat(size, '\0');
  compress2(reinterpret_cast<Bytef*>(idat.data()), &size, raw.data(),
            static_cast<uLong>(raw.size()), 9);
  idat.resize(size);
  writePng(path, width, height, 1, idat);
}

/// An 8-bit PNG whose IDAT is a zlib header followed by bytes that are no deflate stream.
inline void writePngWithCorruptData(const std::filesystem::path& path, std::uint32_t width,
                                    std::uint32_t height) {
  std::string idat = "\x78\x9c";
  for (int i = 0; i < 64; ++i) idat += static_cast<char>(0xFF - i);
  writePng(path, width, height, 8, idat);
}

}  // namespace marblebot_test
