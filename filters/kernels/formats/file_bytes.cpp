// SPDX-License-Identifier: GPL-3.0-or-later
// Reading a file's bytes, and gzip (mesh_formats.h).
#include "formats/mesh_formats.h"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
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
} // namespace meshmark
