#pragma once
// A thread that owns device objects: they live, do their I/O and die there, so
// a slow port never stalls the GUI thread. The owner talks to them only through
// queued calls and signals.
#include <QObject>
#include <QString>
#include <QThread>

#include <memory>
#include <vector>

namespace sma::dev {

class IoThread {
public:
    explicit IoThread(const QString& name);
    ~IoThread(); // destroys the hosted objects in this thread, then stops it
    IoThread(const IoThread&) = delete;
    IoThread& operator=(const IoThread&) = delete;

    // Moves obj (which must have no parent) to this thread; it is deleted there.
    template <class T>
    T* host(std::unique_ptr<T> obj) {
        T* raw = obj.release();
        adopt(raw);
        return raw;
    }
    QThread* thread() { return &thread_; }

private:
    void adopt(QObject* obj);
    QThread thread_;
    std::vector<QObject*> objects_;
};

// Runs f in obj's thread and returns at once.
template <class Obj, class F>
void post(Obj* obj, F&& f) {
    QMetaObject::invokeMethod(obj, std::forward<F>(f), Qt::QueuedConnection);
}

} // namespace sma::dev
