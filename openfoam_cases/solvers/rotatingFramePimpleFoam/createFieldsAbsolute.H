// Fields of the absolute formulation: those of v1912 pimpleFoam (+ MRF)
Info<< "Reading field p\n" << endl;
volScalarField p
(
    IOobject
    (
        "p",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading field U (absolute velocity, frame axes)\n" << endl;
volVectorField U
(
    IOobject
    (
        "U",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

// As pimpleFoam: phi read if present, else flux(U).  phi is the flux
// relative to the frame after the first pressure solution (and in the files
// written); made from U it is the absolute flux, which the first outer
// corrector of a fresh start convects with, exactly as pimpleFoam + MRF.
#include "createPhi.H"

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

singlePhaseTransportModel laminarTransport(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, laminarTransport)
);

Info<< "Creating rotating frame model\n" << endl;
rotatingFrameModel frame(U);

#include "createFvOptions.H"
