#pragma once

/// Marks the conformance kit's public functions: the installed libvilog_conformance.so exports
/// these and nothing else (its copy of the kernel stays hidden). Harmless in the static library
/// the vilog program and the in-tree tests link.
#define VILOG_CONFORMANCE_API __attribute__((visibility("default")))
