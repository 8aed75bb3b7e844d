// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_NLPSS_IO_PLY_HEADER_H
#define CGAL_NLPSS_IO_PLY_HEADER_H

#include <istream>
#include <sstream>
#include <string>

namespace CGAL {
namespace NLPSS {
namespace IO {

/*!
\ingroup PkgNLPSSRef
\brief Checks the header of a PLY stream before it is given to `CGAL::IO::read_PLY()` or
`CGAL::IO::read_point_set()`.

CGAL 5.5's PLY reader (`CGAL/IO/PLY/PLY_reader.h`) dereferences the last element of an empty
list when a `property` line comes before any `element` line: undefined behaviour, a
segmentation fault in practice (found by this package's fuzzer; the input is
`test/Non_local_point_set_surface_3/data/bad_input/property_before_element.ply`). It also
outputs one default point per item of an element that has no properties, since reading an
item then reads nothing and never fails: a header that claims 5 555 555 555 555 vertices
without properties exhausts memory, whatever the file's size (found by the fuzzer too,
`element_without_properties.ply`). This function rejects both and other malformed headers (no
`ply` signature, no valid `format` line, an `element` line without a type and a count, an
element with items but no `property` line, a `vertex` element with items but without `x`, `y`
and `z` properties (CGAL's reader would return that many points at the origin), a `property`
line without a type and a name, no `end_header`), so that such files get a clean error.

Reads the header from the current position and puts the stream back where it was.
\returns true if the header is well formed; otherwise false and the reason in `why` (if given).
*/
inline bool check_PLY_header(std::istream& is, std::string* why = nullptr)
{
  auto fail = [&](const std::string& w, std::size_t line) {
    if (why) *why = w + " (header line " + std::to_string(line) + ")";
    return false;
  };
  const std::istream::pos_type start = is.tellg();
  const std::ios::iostate state = is.rdstate();
  bool ok = true;
  std::string reason;
  {
    std::string line;
    std::size_t n = 0, elements = 0, properties = 0;  // properties of the current element
    long long items = 0;                              // items of the current element
    bool vertices = false, x = false, y = false, z = false;  // the current element's, if it is the vertices
    auto element_ends = [&](std::size_t line) {
      if (elements > 0 && items > 0 && properties == 0)
        return fail("an element with " + std::to_string(items) + " items and no 'property' line", line);
      if (vertices && items > 0 && !(x && y && z))
        return fail("the vertex element has no 'x', 'y' and 'z' properties", line);
      return true;
    };
    bool ended = false;
    while (ok && std::getline(is, line)) {
      ++n;
      std::istringstream iss(line);
      std::string keyword;
      if (n == 1) {
        if (!(iss >> keyword) || keyword != "ply") ok = fail("no 'ply' signature", n);
      } else if (n == 2) {
        std::string format, version;
        if (!(iss >> keyword >> format >> version) || keyword != "format" ||
            (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian"))
          ok = fail("no valid 'format' line", n);
      } else if (!(iss >> keyword)) {
        ok = fail("empty line", n);
      } else if (keyword == "element") {
        std::string type;
        long long count = -1;
        if (!element_ends(n)) ok = false;
        else if (!(iss >> type >> count) || count < 0) ok = fail("an 'element' line needs a type and a count >= 0", n);
        ++elements;
        items = count;
        properties = 0;
        vertices = type == "vertex" || type == "vertices";  // the names CGAL's reader takes points from
        x = y = z = false;
      } else if (keyword == "property") {
        std::string type, name;
        if (elements == 0) ok = fail("a 'property' line before any 'element' line", n);
        else if (!(iss >> type >> name)) ok = fail("a 'property' line needs a type and a name", n);
        else if (type == "list" && !(iss >> name)) ok = fail("a 'property list' line needs two types and a name", n);
        ++properties;
        if (type != "list") { x = x || name == "x"; y = y || name == "y"; z = z || name == "z"; }
      } else if (keyword == "end_header") {
        ok = element_ends(n);
        ended = true;
        break;
      }
    }
    if (ok && !ended) ok = fail("no 'end_header'", n);
  }
  is.clear();
  is.seekg(start);
  is.clear(state);
  return ok;
}

} // namespace IO
} // namespace NLPSS
} // namespace CGAL

#endif // CGAL_NLPSS_IO_PLY_HEADER_H
