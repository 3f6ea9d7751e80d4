// A shared library that is not a vilog plugin at all: no descriptor, no factory.
extern "C" __attribute__((visibility("default"))) int vilog_test_answer() { return 42; }
