#include "devices/common/io_thread.h"

#include "devices/common/sample_blocks.h"

namespace sma::dev {

IoThread::IoThread(const QString& name) {
    registerDeviceMetaTypes();
    thread_.setObjectName(name);
    thread_.start();
}

IoThread::~IoThread() {
    for (QObject* obj : objects_)
        QMetaObject::invokeMethod(obj, [obj] { delete obj; }, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

void IoThread::adopt(QObject* obj) {
    obj->moveToThread(&thread_);
    objects_.push_back(obj);
}

} // namespace sma::dev
