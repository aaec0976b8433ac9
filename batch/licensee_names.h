// SPDX-License-Identifier: GPL-3.0-or-later
// The licensee name rule (docs/batch.md). A licensee's name is a file name
// in the output tree and the word an accusation names, so two names that a
// person reads as one are one: names are compared after Unicode
// normalisation (NFC) and case folding (utf8proc, Unicode's own tables),
// and the characters that make two names look alike while differing are
// refused: control characters (C0, C1), format and other invisible
// characters (Unicode's default-ignorable code points, such as U+200B, and
// U+3164-like fillers), unassigned and private-use code points, line and
// paragraph separators, and white space at either end.
#pragma once

#include <string>

namespace meshmark
{
/// Throws std::invalid_argument saying why name is not a licensee name:
/// empty, longer than 128 bytes, not UTF-8, a path separator, "." or "..",
/// a leading '.', or a refused character (above).
void CheckLicenseeName(const std::string& name);

/// The name's comparison form: NFC of its Unicode case folding. Two names
/// are the same licensee when their folded forms are equal. Throws
/// std::invalid_argument for a name that is not UTF-8.
std::string FoldLicenseeName(const std::string& name);
} // namespace meshmark
