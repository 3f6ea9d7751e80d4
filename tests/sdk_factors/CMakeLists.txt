# The SDK's shared factors (calibration priors), checked with the conformance kit's factor checks.
vilog_add_test(test_sdk_factors SOURCES extrinsic_prior_test.cpp LIBRARIES vilog_conformance)
