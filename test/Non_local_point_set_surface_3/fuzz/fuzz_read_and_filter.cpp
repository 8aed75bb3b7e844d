// Copyright (c) 2026 The NLPSS package authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// libFuzzer target: reading a point set from bytes (PLY, XYZ or OFF, chosen by the first byte)
// and a small NLPSS filtering run (at most 300 samples). Built by `scripts/test.sh --fuzz`
// (clang, -fsanitize=fuzzer,address,undefined, build directory build-fuzz).
#include <nlpss_fuzz_body.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  nlpss_fuzz::run(data, size);
  return 0;
}
