# SPDX-License-Identifier: MIT
# One C style (.clang-format at the top; clang-format from Debian, listed in
# .ci/apt-packages.txt):
#   make format        rewrite every tracked C source and header in place
#   make test-format   fail on any difference, naming the files, and on a source
#                      file without its SPDX-License-Identifier line (LICENSE: MIT)

CLANG_FORMAT ?= clang-format
FORMAT_SRCS  = $(shell git ls-files '*.c' '*.h' 2>/dev/null)
# Every source file names its licence in its first lines.
SPDX_SRCS    = $(shell git ls-files '*.c' '*.h' '*.py' '*.sh' '*.mk' '*.toml' Makefile .ci/run 2>/dev/null)

.PHONY: format test-format
format:
	$(CLANG_FORMAT) -i $(FORMAT_SRCS)

test-format:
	@test -n "$(FORMAT_SRCS)" || { echo "test-format: no C sources found (not a git checkout?)"; exit 1; }
	@bad=$$(for f in $(FORMAT_SRCS); do $(CLANG_FORMAT) --dry-run --Werror "$$f" >/dev/null 2>&1 || echo "$$f"; done); \
	if [ -n "$$bad" ]; then echo "test-format: not formatted (run make format):"; echo "$$bad"; exit 1; fi; \
	echo "test-format: $(words $(FORMAT_SRCS)) C files match .clang-format"
	@bad=$$(for f in $(SPDX_SRCS); do head -n 3 "$$f" | grep -q 'SPDX-License-Identifier: MIT' || echo "$$f"; done); \
	if [ -n "$$bad" ]; then echo "test-format: no SPDX-License-Identifier line in the first 3 lines:"; echo "$$bad"; exit 1; fi; \
	echo "test-format: $(words $(SPDX_SRCS)) source files name their licence (SPDX)"

TESTS += test-format
