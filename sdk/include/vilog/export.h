#pragma once
// Symbol visibility for the SDK library. Plugins are built with -fvisibility=hidden; the SDK's
// interface classes keep default visibility so that their type information (and so
// dynamic_cast and exceptions) is one and the same in the kernel and in every plugin.
#define VILOG_API __attribute__((visibility("default")))
