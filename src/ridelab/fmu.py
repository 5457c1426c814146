"""FMU export: a vehicle (and a linear controller) as an FMI 2.0 co-simulation FMU.

The FMU is native: ridelab writes C source holding the model's exact discretisation at a fixed
step and compiles it with the system C compiler (``cc``) into the FMU's binary; the FMU needs
no Python at run time. The source is shipped in the FMU's ``sources/`` folder too, so the FMU
can be compiled for another platform (FMI 2.0, 2.10).

What the FMU computes (``conventions.md``, "FMU export"): the vehicle's linear model
(`Vehicle.linear_model`: no tyre lift-off, no bump stops), closed with a linear controller when
one is given (`ridelab.controllers.closed_loop`, the controller in continuous time), discretised
exactly at step ``dt`` (`ridelab.simulation.discrete.discretize`): road and load inputs with a
first-order hold (linear over a step, from the value and the derivative the master sets with
``fmi2SetRealInputDerivatives``; held when it sets none), actuator inputs with a zero-order hold.
A communication step must be a whole number of steps ``dt``. This is the recursion
`ridelab.simulate` runs for the same linear model, so both agree to rounding when the master
gives the inputs' forward slopes.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import subprocess
import tempfile
import zipfile
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from .catalogue import EXOGENOUS_PARTS
from .errors import ComputationError, InputError
from .linear import LinearModel

__all__ = ["EXOGENOUS_PREFIXES", "FmuModel", "build_fmu_model", "export_fmu"]

EXOGENOUS_PREFIXES = tuple(f"{part}." for part in EXOGENOUS_PARTS if part != "sensor")
"""Inputs known in advance (first-order hold): ``("road.", "load.")``, the exogenous parts of
`ridelab.catalogue.EXOGENOUS_PARTS` a vehicle's linear model has (sensor noise is an input a
simulation adds). The others (actuators) are held over a step. `FmuModel` splits a model's
inputs by its catalogue (`ridelab.catalogue.Catalogue.exogenous`), as a simulation does."""


class FmuModel:
    """The discrete model an FMU runs: matrices, names and units.

    Attributes
    ----------
    model : LinearModel
        the continuous model (the vehicle, or its closed loop).
    dt : float
        the FMU's internal step [s].
    exogenous, held, outputs : tuple of str
        input names (first-order hold, zero-order hold) and output names.
    phi, g1, g2, gh : ndarray
        x[k+1] = phi x[k] + g1 e[k] + g2 (e[k+1] - e[k]) + gh h[k].
    C, De, Dh : ndarray
        y[k] = C x[k] + De e[k] + Dh h[k].
    """

    def __init__(self, model: LinearModel, dt: float, outputs: Sequence[str]) -> None:
        from .simulation.discrete import discretize

        self.model = model
        self.dt = dt
        known = set(model.catalogue.exogenous())
        self.exogenous = tuple(u for u in model.inputs if u in known)
        self.held = tuple(u for u in model.inputs if u not in known)
        self.outputs = tuple(outputs)
        ie = [model.input_index(u) for u in self.exogenous]
        ih = [model.input_index(u) for u in self.held]
        iy = [model.output_index(y) for y in self.outputs]
        disc = discretize(model.A, model.B[:, ie], model.B[:, ih], dt)
        self.phi, self.g1, self.g2, self.gh = disc.phi, disc.g1, disc.g2, disc.gh
        self.C = model.C[iy]
        self.De = model.D[np.ix_(iy, ie)]
        self.Dh = model.D[np.ix_(iy, ih)]

    @property
    def output_names(self) -> tuple[str, ...]:
        """The outputs' names in the FMU: an output named like an input (``road.fl.z``,
        ``act.fl.force``) is called ``<name>_out`` (FMI names are unique)."""
        inputs = {*self.exogenous, *self.held}
        return tuple(f"{y}_out" if y in inputs else y for y in self.outputs)

    @property
    def units(self) -> dict[str, str]:
        """Unit of every input and output (`conventions.md`)."""
        return {n: self.model.units.get(n, "") for n in (*self.exogenous, *self.held,
                                                        *self.outputs)}

    def guid(self) -> str:
        """A GUID from the model's matrices and names (the same model gives the same one)."""
        digest = hashlib.sha256()
        for array in (self.phi, self.g1, self.g2, self.gh, self.C, self.De, self.Dh):
            digest.update(np.ascontiguousarray(array).tobytes())
        digest.update("|".join((*self.exogenous, *self.held, *self.outputs)).encode())
        h = digest.hexdigest()
        return f"{{{h[:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:32]}}}"


def build_fmu_model(car: Any, *, controller: Any = "passive",
                    outputs: Sequence[str] | None = None, dt: float = 1e-3) -> FmuModel:
    """The discrete model of a vehicle (and a linear controller) for an FMU.

    Parameters
    ----------
    car : Vehicle
    controller : str or LinearController
        ``"passive"``, a spec of a linear (state-space) controller family or a designed one.
    outputs : sequence of str, optional
        output signal names (default every output of the model).
    dt : float
        the internal step [s], > 0.

    Raises
    ------
    InputError
        an unknown output, a bad step, or a controller that is not a linear one.

    Notes
    -----
    The controller runs in continuous time inside the FMU (its closed loop is discretised
    exactly); a controller's ``sample_time`` is not applied, while `ridelab.simulate` runs it
    sampled, so the two differ by the sampling (order dt).
    """
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0.0):
        raise InputError(f"dt = {dt!r} must be a finite number > 0 [s]", where="dt")
    model = car.linear_model()
    if not (isinstance(controller, str) and controller == "passive") and controller is not None:
        from .controllers import LinearController, closed_loop, parse_controller

        ctrl = parse_controller(controller, car) if isinstance(controller, str) else controller
        if not isinstance(ctrl, LinearController):
            raise InputError(f"controller {getattr(ctrl, 'name', controller)!r} is not a "
                             f"continuous state-space controller (a {type(ctrl).__name__}): an "
                             "FMU holds a continuous linear model; export lqr (design="
                             "continuous), hinf, active-skyhook or the passive car",
                             where="controller")
        model = closed_loop(model, ctrl)  # continuous time: a sample_time is not applied
    chosen = model.outputs if outputs is None else tuple(outputs)
    if not chosen:
        raise InputError("name at least one output", where="outputs")
    for name in chosen:
        model.output_index(name)  # an unknown name lists the known ones
    return FmuModel(model, float(dt), chosen)


def _c_array(name: str, array: np.ndarray) -> str:
    flat = np.ascontiguousarray(array, dtype=float).ravel()
    if flat.size == 0:
        return f"static const double {name}[1] = {{0.0}};\n"
    body = ",\n  ".join(", ".join(f"{v:.17g}" for v in flat[i:i + 4])
                        for i in range(0, flat.size, 4))
    return f"static const double {name}[{flat.size}] = {{\n  {body}\n}};\n"


_C_TEMPLATE = r"""/* FMI 2.0 co-simulation FMU generated by ridelab {version}: {model_name}
 * x[k+1] = PHI x[k] + G1 e[k] + G2 (e[k+1] - e[k]) + GH h[k],  y = C x + DE e + DH h
 * e: road and load inputs (first-order hold from the input derivatives), h: held inputs.
 * Self-contained: the FMI 2.0 types and signatures are declared below. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
typedef enum {{ fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending }} fmi2Status;
typedef enum {{ fmi2ModelExchange, fmi2CoSimulation }} fmi2Type;
typedef enum {{ fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime,
               fmi2Terminated }} fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void*);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {{
  const fmi2CallbackLogger logger;
  const fmi2CallbackAllocateMemory allocateMemory;
  const fmi2CallbackFreeMemory freeMemory;
  const fmi2StepFinished stepFinished;
  const fmi2ComponentEnvironment componentEnvironment;
}} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#define NX {nx}
#define NE {ne}
#define NH {nh}
#define NY {ny}
#define NU (NE + NH)
#define GUID "{guid}"
static const double DT = {dt:.17g};

{arrays}
typedef struct {{
  double x[NX > 0 ? NX : 1], next[NX > 0 ? NX : 1];
  double e[NE > 0 ? NE : 1], de[NE > 0 ? NE : 1], h[NH > 0 ? NH : 1];
  double t, t_set;
  fmi2CallbackLogger logger;
  fmi2ComponentEnvironment env;
  char name[128];
}} Model;

static void say(Model* m, fmi2Status status, const char* message) {{
  if (m && m->logger) m->logger(m->env, m->name, status, "ridelab", "%s", message);
}}

static void current_inputs(const Model* m, double* e) {{
  double elapsed = m->t - m->t_set;
  for (int i = 0; i < NE; i++) e[i] = m->e[i] + elapsed * m->de[i];
}}

static double output(const Model* m, int j, const double* e) {{
  double y = 0.0;
  for (int i = 0; i < NX; i++) y += C[j * (NX > 0 ? NX : 1) + i] * m->x[i];
  for (int i = 0; i < NE; i++) y += DE[j * (NE > 0 ? NE : 1) + i] * e[i];
  for (int i = 0; i < NH; i++) y += DH[j * (NH > 0 ? NH : 1) + i] * m->h[i];
  return y;
}}

static void step(Model* m, const double* e, const double* de_dt) {{
  for (int r = 0; r < NX; r++) {{
    double s = 0.0;
    for (int i = 0; i < NX; i++) s += PHI[r * NX + i] * m->x[i];
    for (int i = 0; i < NE; i++) s += G1[r * NE + i] * e[i] + G2[r * NE + i] * de_dt[i];
    for (int i = 0; i < NH; i++) s += GH[r * NH + i] * m->h[i];
    m->next[r] = s;
  }}
  memcpy(m->x, m->next, sizeof(double) * (NX > 0 ? NX : 1));
}}

EXPORT const char* fmi2GetTypesPlatform(void) {{ return "default"; }}
EXPORT const char* fmi2GetVersion(void) {{ return "2.0"; }}
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                      const fmi2String cats[]) {{
  (void)c; (void)on; (void)n; (void)cats; return fmi2OK;
}}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String resources, const fmi2CallbackFunctions* f,
                                     fmi2Boolean visible, fmi2Boolean logging) {{
  (void)resources; (void)visible; (void)logging;
  if (type != fmi2CoSimulation || !guid || strcmp(guid, GUID) != 0) {{
    if (f && f->logger) f->logger(f->componentEnvironment, name, fmi2Error, "ridelab",
                                  "%s", "wrong FMU type or GUID");
    return NULL;
  }}
  Model* m = (Model*)calloc(1, sizeof(Model));
  if (!m) return NULL;
  if (f) {{ m->logger = f->logger; m->env = f->componentEnvironment; }}
  strncpy(m->name, name ? name : "ridelab", sizeof(m->name) - 1);
  return m;
}}

EXPORT void fmi2FreeInstance(fmi2Component c) {{ free(c); }}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol,
                                      fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {{
  (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
  Model* m = (Model*)c; m->t = start; m->t_set = start; return fmi2OK;
}}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {{ (void)c; return fmi2OK; }}
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {{ (void)c; return fmi2OK; }}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) {{ (void)c; return fmi2OK; }}
EXPORT fmi2Status fmi2Reset(fmi2Component c) {{
  Model* m = (Model*)c;
  fmi2CallbackLogger logger = m->logger; fmi2ComponentEnvironment env = m->env;
  char name[128]; memcpy(name, m->name, sizeof(name));
  memset(m, 0, sizeof(Model));
  m->logger = logger; m->env = env; memcpy(m->name, name, sizeof(name));
  return fmi2OK;
}}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                              fmi2Real value[]) {{
  Model* m = (Model*)c;
  double e[NE > 0 ? NE : 1];
  current_inputs(m, e);
  for (size_t k = 0; k < n; k++) {{
    unsigned int r = vr[k];
    if (r < NE) value[k] = e[r];
    else if (r < NU) value[k] = m->h[r - NE];
    else if (r < NU + NY) value[k] = output(m, (int)(r - NU), e);
    else {{ say(m, fmi2Error, "unknown value reference"); return fmi2Error; }}
  }}
  return fmi2OK;
}}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                              const fmi2Real value[]) {{
  Model* m = (Model*)c;
  for (size_t k = 0; k < n; k++) {{
    unsigned int r = vr[k];
    if (r < NE) {{
      double e[NE > 0 ? NE : 1];
      current_inputs(m, e);
      for (int i = 0; i < NE; i++) m->e[i] = e[i];  /* restart the ramps at the current time */
      m->t_set = m->t;
      m->e[r] = value[k];
      m->de[r] = 0.0;  /* held until a derivative is set */
    }} else if (r < NU) m->h[r - NE] = value[k];
    else {{ say(m, fmi2Error, "only inputs can be set"); return fmi2Error; }}
  }}
  return fmi2OK;
}}

static fmi2Status none(fmi2Component c, size_t n) {{
  if (n == 0) return fmi2OK;
  say((Model*)c, fmi2Error, "this FMU has Real variables only");
  return fmi2Error;
}}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 fmi2Integer v[]) {{ (void)vr; (void)v; return none(c, n); }}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Integer v[]) {{ (void)vr; (void)v; return none(c, n); }}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 fmi2Boolean v[]) {{ (void)vr; (void)v; return none(c, n); }}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Boolean v[]) {{ (void)vr; (void)v; return none(c, n); }}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                fmi2String v[]) {{ (void)vr; (void)v; return none(c, n); }}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                const fmi2String v[]) {{ (void)vr; (void)v; return none(c, n); }}

static fmi2Status unsupported(fmi2Component c) {{
  say((Model*)c, fmi2Error, "not supported by this FMU");
  return fmi2Error;
}}
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) {{
  (void)s; return unsupported(c); }}
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {{
  (void)s; return unsupported(c); }}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) {{
  (void)s; return unsupported(c); }}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* n) {{
  (void)s; (void)n; return unsupported(c); }}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[],
                                        size_t n) {{ (void)s; (void)b; (void)n;
  return unsupported(c); }}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n,
                                          fmi2FMUstate* s) {{ (void)b; (void)n; (void)s;
  return unsupported(c); }}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
    size_t nu, const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {{
  (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz; return unsupported(c); }}

EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                              size_t n, const fmi2Integer order[],
                                              const fmi2Real value[]) {{
  Model* m = (Model*)c;
  for (size_t k = 0; k < n; k++) {{
    if (order[k] != 1) {{ say(m, fmi2Error, "only first derivatives"); return fmi2Error; }}
    if (vr[k] < NE) m->de[vr[k]] = value[k];
    else if (vr[k] >= NU) {{ say(m, fmi2Error, "not an input"); return fmi2Error; }}
    /* actuator inputs are held over a step: their derivatives are not used */
  }}
  return fmi2OK;
}}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
    size_t n, const fmi2Integer order[], fmi2Real value[]) {{
  (void)vr; (void)n; (void)order; (void)value; return unsupported(c); }}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {{
  (void)noPrior;
  Model* m = (Model*)c;
  double count = h / DT;
  long n = lround(count);
  if (n < 1 || fabs(n * DT - h) > 1e-9 * (h > DT ? h : DT)) {{
    say(m, fmi2Error, "the communication step must be a whole number of the FMU's step dt");
    return fmi2Error;
  }}
  m->t = t;
  double e[NE > 0 ? NE : 1], rise[NE > 0 ? NE : 1];
  for (long k = 0; k < n; k++) {{
    current_inputs(m, e);
    for (int i = 0; i < NE; i++) rise[i] = m->de[i] * DT;
    step(m, e, rise);
    m->t = t + (double)(k + 1) * DT;
  }}
  m->t = t + h;
  return fmi2OK;
}}
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {{ return unsupported(c); }}
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* v) {{
  (void)s; (void)v; return unsupported(c); }}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {{
  if (s == fmi2LastSuccessfulTime) {{ *v = ((Model*)c)->t; return fmi2OK; }}
  return unsupported(c); }}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                       fmi2Integer* v) {{ (void)s; (void)v;
  return unsupported(c); }}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                       fmi2Boolean* v) {{
  if (s == fmi2Terminated) {{ *v = 0; return fmi2OK; }}
  return unsupported(c); }}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* v) {{
  (void)s; (void)v; return unsupported(c); }}
"""


def c_source(fm: FmuModel, model_name: str) -> str:
    """The FMU's C source (self-contained, FMI 2.0 co-simulation)."""
    from . import __version__

    arrays = "".join(_c_array(n, a) for n, a in (
        ("PHI", fm.phi), ("G1", fm.g1), ("G2", fm.g2), ("GH", fm.gh), ("C", fm.C),
        ("DE", fm.De), ("DH", fm.Dh)))
    return _C_TEMPLATE.format(version=__version__, model_name=model_name.replace("*/", ""),
                              nx=fm.phi.shape[0], ne=len(fm.exogenous), nh=len(fm.held),
                              ny=len(fm.outputs), guid=fm.guid(), dt=fm.dt, arrays=arrays)


def model_description(fm: FmuModel, *, model_name: str, identifier: str,
                      description: str = "") -> str:
    """The FMU's ``modelDescription.xml`` (FMI 2.0)."""
    from . import __version__

    units = fm.units
    units.update({fmi: units[y] for fmi, y in zip(fm.output_names, fm.outputs, strict=True)})
    names = [*fm.exogenous, *fm.held, *fm.output_names]
    unit_names = sorted({u for u in units.values() if u})
    variables = []
    for vr, name in enumerate(names):
        unit = f" unit={quoteattr(units[name])}" if units[name] else ""
        if vr < len(fm.exogenous) + len(fm.held):
            hold = "linear over a step" if vr < len(fm.exogenous) else "held over a step"
            variables.append(
                f'    <ScalarVariable name={quoteattr(name)} valueReference="{vr}" '
                f'causality="input" variability="continuous" description="input, {hold}">\n'
                f'      <Real start="0"{unit}/>\n    </ScalarVariable>')
        else:
            variables.append(
                f'    <ScalarVariable name={quoteattr(name)} valueReference="{vr}" '
                f'causality="output" variability="continuous" initial="calculated">\n'
                f'      <Real{unit}/>\n    </ScalarVariable>')
    first = len(fm.exogenous) + len(fm.held) + 1
    unknowns = "\n".join(f'      <Unknown index="{first + k}"/>' for k in range(len(fm.outputs)))
    now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    unit_xml = "\n".join(f"    <Unit name={quoteattr(u)}/>" for u in unit_names)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(model_name)} guid="{fm.guid()}"
  description={quoteattr(description or model_name)} generationTool="ridelab {__version__}"
  generationDateAndTime="{now}" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="{identifier}" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true" maxOutputDerivativeOrder="0"
    canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
{unit_xml}
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="{fm.dt:.17g}"/>
  <ModelVariables>
{chr(10).join(variables)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{unknowns}
    </Outputs>
    <InitialUnknowns>
{unknowns}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def _compiler() -> str:
    for name in (os.environ.get("CC") or "", "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    raise InputError("FMU export compiles C source and needs a C compiler (cc, gcc or clang) "
                     "on PATH, or CC set", where="fmu")


def export_fmu(car: Any, path: str | os.PathLike[str], *, controller: Any = "passive",
               outputs: Sequence[str] | None = None, dt: float = 1e-3,
               identifier: str | None = None, prepared: FmuModel | None = None) -> Path:
    """Write a vehicle (closed with a linear controller) as an FMI 2.0 co-simulation FMU.

    Parameters
    ----------
    car : Vehicle
    path : str or path-like
        the ``.fmu`` file to write.
    controller : str or LinearController
        ``"passive"`` or a linear controller (see `build_fmu_model`).
    outputs : sequence of str, optional
        the FMU's outputs (default every output of the model).
    dt : float
        the FMU's internal step [s]; communication steps are whole multiples of it.
    identifier : str, optional
        the FMI model identifier (the binary's name; default the file's stem, made a C name).
    prepared : FmuModel, optional
        the model `build_fmu_model` made for these arguments (not built again).

    Returns
    -------
    Path
        the FMU written (a zip: ``modelDescription.xml``, ``binaries/linux64/<id>.so``,
        ``sources/<id>.c``).

    Raises
    ------
    InputError
        bad arguments or no C compiler. `ComputationError` when the compiler fails.
    """
    import sys

    from .fileio import atomic_path

    target = Path(path)
    if target.suffix.lower() != ".fmu":
        raise InputError("an FMU file name ends in .fmu", where=str(target))
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise InputError("the folder of this output file does not exist", where=str(target))
    ident = identifier or "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in target.stem)
    if not ident or not (ident[0].isalpha() or ident[0] == "_"):
        ident = f"ridelab_{ident}"
    fm = prepared or build_fmu_model(car, controller=controller, outputs=outputs, dt=dt)
    name = getattr(car, "name", "ridelab vehicle")
    platform = {"linux": "linux64", "darwin": "darwin64"}.get(sys.platform)
    if platform is None:
        raise InputError(f"FMU export compiles for Linux or macOS, not {sys.platform}",
                         where="fmu")
    compiler = _compiler()
    source = c_source(fm, name)
    with tempfile.TemporaryDirectory(prefix="ridelab-fmu-") as work:
        c_file = Path(work) / f"{ident}.c"
        c_file.write_text(source)
        library = Path(work) / f"{ident}.{'dylib' if platform == 'darwin64' else 'so'}"
        proc = subprocess.run([compiler, "-O2", "-fPIC", "-shared", "-o", str(library),
                               str(c_file), "-lm"], capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise ComputationError(f"the C compiler failed on the FMU source: "
                                   f"{proc.stderr.strip().splitlines()[-1:] or proc.returncode}")
        xml = model_description(fm, model_name=name, identifier=ident,
                                description=f"ridelab {name}: {fm.model.name}")
        with atomic_path(target) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            z.write(library, f"binaries/{platform}/{library.name}")
            z.writestr(f"sources/{ident}.c", source)
    return target
