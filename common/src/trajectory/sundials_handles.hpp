// Owning handles for the SUNDIALS objects the CVODE integrator uses (style.md 9: RAII for
// every C handle). Each frees its object exactly once, also when a constructor throws
// after a partial allocation; each converts to the raw handle the C API takes.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nonlinearsolver.h>

namespace ragmop::sundials {

template <class T, class Free>
class Handle {
public:
    Handle() = default;
    explicit Handle(T raw) : raw_(raw) {}
    ~Handle() {
        if (raw_) Free{}(raw_);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    operator T() const { return raw_; }
    T operator->() const { return raw_; }  // for the NV_DATA_S macro
    explicit operator bool() const { return raw_ != nullptr; }

private:
    T raw_ = nullptr;
};

struct FreeContext {
    void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct FreeVector {
    void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct FreeNonlinearSolver {
    void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct FreeCvode {
    void operator()(void* mem) const { CVodeFree(&mem); }
};

using Context = Handle<SUNContext, FreeContext>;
using Vector = Handle<N_Vector, FreeVector>;
using NonlinearSolver = Handle<SUNNonlinearSolver, FreeNonlinearSolver>;
using Cvode = Handle<void*, FreeCvode>;

}  // namespace ragmop::sundials
