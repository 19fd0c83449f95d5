// The error kinds and their exit codes (docs/cli.md, "Exit codes"), and
// programmer errors thrown as BugError, so that main reports them as bugs
// (exit 70) rather than as failures of the user's render.
#include <gtest/gtest.h>

#include <csignal>

#include "bvh.h"
#include "error.h"
#include "methods.h"

namespace rt {
namespace {

TEST(ErrorKinds, ExitCodesAreTheDocumentedOnes) {
    EXPECT_EQ(exitCodeOf(ErrorKind::Failure, 0), 1);
    EXPECT_EQ(exitCodeOf(ErrorKind::Input, 0), 2);
    EXPECT_EQ(exitCodeOf(ErrorKind::Bug, 0), 70);
    EXPECT_EQ(exitCodeOf(ErrorKind::Cancelled, SIGHUP), 129);
    EXPECT_EQ(exitCodeOf(ErrorKind::Cancelled, SIGINT), 130);
    EXPECT_EQ(exitCodeOf(ErrorKind::Cancelled, SIGTERM), 143);
}

// The kind of what `f` throws; fails the test if it throws anything but an rt::Error.
template <class F>
ErrorKind kindThrownBy(F f) {
    try {
        f();
    } catch (const Error& e) {
        return e.kind();
    } catch (...) {
        ADD_FAILURE() << "threw something other than an rt::Error";
        return ErrorKind::Failure;
    }
    ADD_FAILURE() << "threw nothing";
    return ErrorKind::Failure;
}

TEST(ErrorKinds, ABrokenPreconditionIsABug) {
    Scene scene;
    scene.spheres.push_back(Sphere{});
    scene.spheres.push_back(Sphere{});
    EXPECT_EQ(kindThrownBy([&] { buildBvh(scene, BvhOptions{4, 1, 1}); }), ErrorKind::Bug);
}

TEST(ErrorKinds, AnEnumValueWithoutANameIsABug) {
    EXPECT_EQ(kindThrownBy([] { toString(static_cast<TriangleMethod>(250)); }), ErrorKind::Bug);
}

}  // namespace
}  // namespace rt
