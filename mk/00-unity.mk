# SPDX-License-Identifier: MIT
# Unity (ThrowTheSwitch): from Debian's cjson source package, pinned and
# SHA-256 verified by tools/scripts/fetch_unity.sh. Point UNITY_DIR at your
# own checkout (the folder holding src/unity.c) to skip the download.
UNITY_DIR ?= $(BUILD)/unity
UNITY_SRC := $(UNITY_DIR)/src/unity.c
UNITY_INC := -I$(UNITY_DIR)/src
# Unity's own flags: 64-bit ints off, float and double assertions on.
UNITY_DEFS := -DUNITY_INCLUDE_DOUBLE -DUNITY_SUPPORT_64

$(BUILD)/unity/src/unity.c:
	tools/scripts/fetch_unity.sh $(BUILD)/unity
