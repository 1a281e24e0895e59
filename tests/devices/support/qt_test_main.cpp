// GoogleTest main with a QCoreApplication, for the device tests that need an
// event loop. Headless: no display is ever needed.
#include <QCoreApplication>

#include <gtest/gtest.h>

#include "devices/common/sample_blocks.h"

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QCoreApplication app(argc, argv);
    sma::dev::registerDeviceMetaTypes();
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
