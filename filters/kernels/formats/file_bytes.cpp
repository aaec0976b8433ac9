// SPDX-License-Identifier: GPL-3.0-or-later
// Reading a file's bytes, and gzip (mesh_formats.h).
#include "formats/mesh_formats.h"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <zlib.h>

namespace meshmark
{
std::string ReadFileBytes(const std::string& path, std::uint64_t max_bytes)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  std::string out;
  // A regular file's size, reserved at once (no doubling of the buffer).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && static_cast<std::uint64_t>(size) <= max_bytes)
    out.reserve(static_cast<std::size_t>(size));
  in.clear();
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
  {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > max_bytes)
      throw InputError(path + ": longer than " + std::to_string(max_bytes) +
                       " bytes (a device or pipe that does not end?)");
  }
  if (in.bad())
  {
    throw InputError(path + ": read error");
  }
  return out;
}

std::string Gunzip(const std::string& compressed, const std::string& name, std::uint64_t max_bytes)
{
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) // 15 + 32: accept gzip and zlib headers
  {
    throw InputError(name + ": zlib initialisation failed");
  }
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  zs.avail_in = static_cast<uInt>(compressed.size());
  std::string out;
  char buf[1 << 16];
  int ret;
  do
  {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret != Z_OK && ret != Z_STREAM_END)
    {
      inflateEnd(&zs);
      throw InputError(name + ": corrupt or truncated gzip data");
    }
    out.append(buf, sizeof(buf) - zs.avail_out);
    if (out.size() > max_bytes)
    {
      inflateEnd(&zs);
      throw InputError(name + ": expands to more than " + std::to_string(max_bytes >> 20) +
                       " MiB, the cap on gzip input (--max-gz-size)");
    }
  } while (ret != Z_STREAM_END && (zs.avail_in > 0 || zs.avail_out == 0));
  inflateEnd(&zs);
  if (ret != Z_STREAM_END)
  {
    throw InputError(name + ": truncated gzip data");
  }
  return out;
}

std::string Gzip(const std::string& bytes)
{
  z_stream zs{};
  // 15 + 16: a gzip header (zlib writes it with no name and time 0).
  if (deflateInit2(&zs, 9, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: cannot initialise zlib");
  std::string out(deflateBound(&zs, static_cast<uLong>(bytes.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  const std::size_t n = out.size() - zs.avail_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END)
    throw std::runtime_error("gzip: compression failed");
  out.resize(n);
  return out;
}
} // namespace meshmark
