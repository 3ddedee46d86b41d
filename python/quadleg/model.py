"""What a map needs of the FMU's modelDescription.xml: its parameters, the
controller codes and the outputs' value references. Everything is read from the
description, so nothing here repeats a number the Rust side defines."""

from dataclasses import dataclass

from fmpy import read_model_description


def _bound(x):
    return None if x is None else float(x)


@dataclass(frozen=True)
class Variable:
    vr: int
    type: str  # Real, Integer, Enumeration, Boolean or String
    start: object
    min: float | None
    max: float | None

    @property
    def integer(self):
        return self.type in ("Integer", "Enumeration")


@dataclass(frozen=True)
class Model:
    guid: str
    identifier: str
    parameters: dict  # name -> Variable, every causality="parameter" variable
    outputs: dict  # name -> value reference
    controllers: dict  # Controller enumeration: item name -> code

    @classmethod
    def read(cls, fmu):
        md = read_model_description(str(fmu))
        parameters, outputs = {}, {}
        for v in md.modelVariables:
            if v.causality == "parameter":
                number = int if v.type in ("Integer", "Enumeration") else float if v.type == "Real" else str
                start = None if v.start is None else number(v.start)
                parameters[v.name] = Variable(v.valueReference, v.type, start, _bound(v.min), _bound(v.max))
            elif v.causality == "output":
                outputs[v.name] = v.valueReference
        (controller,) = [t for t in md.typeDefinitions if t.name == "Controller"]
        return cls(
            guid=md.guid,
            identifier=md.coSimulation.modelIdentifier,
            parameters=parameters,
            outputs=outputs,
            controllers={i.name: int(i.value) for i in controller.items},
        )

    def elements(self, name):
        """The parameters that `name` sets: itself, or a vector's elements
        `name[1]`, `name[2]`, ...; empty when the FMU has no such parameter."""
        if name in self.parameters:
            return [name]
        elements = []
        while f"{name}[{len(elements) + 1}]" in self.parameters:
            elements.append(f"{name}[{len(elements) + 1}]")
        return elements
