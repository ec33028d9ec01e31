/*---------------------------------------------------------------------------*\
    monocopter: rotating reference frame with a time-varying rotation rate.
\*---------------------------------------------------------------------------*/

#include "rotatingFrameModel.H"
#include "ddtScheme.H"
#include "addToRunTimeSelectionTable.H"
#include "emptyPolyPatch.H"

namespace Foam
{
    defineTypeNameAndDebug(rotatingFrameModel, 0);
}

const Foam::word Foam::rotatingFrameModel::dictName("rotatingFrameProperties");


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::rotatingFrameModel::readCoeffs()
{
    const dictionary& dict = *this;

    origin_ = dict.get<vector>("origin");

    const vector axis(dict.get<vector>("axis"));
    if (mag(axis) < VSMALL)
    {
        FatalIOErrorInFunction(dict)
            << "Entry 'axis' " << axis << " has zero length in "
            << dict.name() << ": give a non-zero rotation axis"
            << exit(FatalIOError);
    }
    axis_ = axis/mag(axis);

    omega_ = Function1<scalar>::New("omega", dict);

    coriolis_ = dict.lookupOrDefault<Switch>("coriolisForce", true);
    centrifugal_ = dict.lookupOrDefault<Switch>("centrifugalForce", true);
    euler_ = dict.lookupOrDefault<Switch>("eulerForce", true);

    formulation_ = readFormulation(dict);

    nonRotatingPatches_ =
        dict.lookupOrDefault<wordRes>("nonRotatingPatches", wordRes());

    if (formulation_ == ABSOLUTE)
    {
        // The absolute form has one frame term, Omega x U; the relative
        // form's three terms have no switch there
        for (const word key : {"coriolisForce", "centrifugalForce", "eulerForce"})
        {
            if (!dict.lookupOrDefault<Switch>(key, true))
            {
                FatalIOErrorInFunction(dict)
                    << "Entry '" << key << " off' in " << dict.name()
                    << " with 'formulation absolute': the absolute"
                    << " formulation has no separate " << key
                    << " term; remove the entry" << exit(FatalIOError);
            }
        }
        setPatchMotion();
    }
    else if (dict.found("nonRotatingPatches"))
    {
        FatalIOErrorInFunction(dict)
            << "Entry 'nonRotatingPatches' in " << dict.name()
            << " is for 'formulation absolute'; in the relative formulation"
            << " give the walls at rest the rotatingFrameFarfield condition"
            << " on Urel" << exit(FatalIOError);
    }
}


void Foam::rotatingFrameModel::setPatchMotion()
{
    const polyBoundaryMesh& patches = mesh_.boundaryMesh();
    const labelHashSet fixedSet(patches.patchSet(nonRotatingPatches_, false));

    // A name that matches no patch would leave a wall turning unnoticed
    // (MRFZone only warns)
    for (const wordRe& key : nonRotatingPatches_)
    {
        if (patches.patchSet(wordRes(1, key), false).empty())
        {
            FatalIOErrorInFunction(*this)
                << "Entry 'nonRotatingPatches' in " << name() << ": '"
                << key << "' matches no patch (patches: "
                << patches.names() << ')' << exit(FatalIOError);
        }
    }

    // As MRFZone::setMRFFaces with every cell in the zone: 1 included
    // (turns with the frame), 2 excluded (coupled or nonRotatingPatches),
    // 0 empty
    patchMotion_.setSize(patches.size());
    forAll(patches, patchi)
    {
        const polyPatch& pp = patches[patchi];
        if (pp.coupled() || fixedSet.found(patchi))
        {
            patchMotion_[patchi] = 2;
        }
        else if (!isA<emptyPolyPatch>(pp))
        {
            patchMotion_[patchi] = 1;
        }
        else
        {
            patchMotion_[patchi] = 0;
        }
    }
}


Foam::rotatingFrameModel::formulationType
Foam::rotatingFrameModel::readFormulation(const dictionary& dict)
{
    const word name(dict.lookupOrDefault<word>("formulation", "relative"));
    if (name == "relative")
    {
        return RELATIVE;
    }
    if (name == "absolute")
    {
        return ABSOLUTE;
    }
    FatalIOErrorInFunction(dict)
        << "Entry 'formulation' is '" << name << "' in " << dict.name()
        << ": allowed relative (Urel, default) or absolute (U)"
        << exit(FatalIOError);
    return RELATIVE;
}


Foam::rotatingFrameModel::formulationType
Foam::rotatingFrameModel::readFormulation(const fvMesh& mesh)
{
    const IOdictionary dict
    (
        IOobject
        (
            dictName,
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false   // not registered: the model registers its own copy
        )
    );
    return readFormulation(dict);
}


Foam::tmp<Foam::vectorField> Foam::rotatingFrameModel::frameVelocity
(
    const vector& omegaVec,
    const vectorField& positions
) const
{
    // Same operations as SRF::SRFModel::velocity (exact match at constant
    // rate)
    return
        omegaVec
      ^ (
            (positions - origin_)
          - axis_*(axis_ & (positions - origin_))
        );
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::rotatingFrameModel::rotatingFrameModel(const volVectorField& Urel)
:
    IOdictionary
    (
        IOobject
        (
            dictName,
            Urel.time().constant(),
            Urel.db(),
            IOobject::MUST_READ_IF_MODIFIED,
            IOobject::NO_WRITE
        )
    ),
    Urel_(Urel),
    mesh_(Urel.mesh()),
    origin_(Zero),
    axis_(0, 0, 1),
    omega_(),
    coriolis_(true),
    centrifugal_(true),
    euler_(true),
    formulation_(RELATIVE),
    nonRotatingPatches_(),
    patchMotion_(),
    Uframe_
    (
        IOobject
        (
            "Uframe",
            mesh_.time().timeName(),
            mesh_,
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        mesh_,
        dimensionedVector(dimVelocity, Zero)
    ),
    angleTime_(0),
    angle_(0)
{
    readCoeffs();

    Info<< "Rotating frame: origin " << origin_ << " axis " << axis_
        << ", omega(t) '" << omega_->type() << "'"
        << ", Coriolis " << (coriolis_ ? "on" : "off")
        << ", centrifugal " << (centrifugal_ ? "on" : "off")
        << ", Euler " << (euler_ ? "on" : "off")
        << ", formulation "
        << (formulation_ == ABSOLUTE ? "absolute (U)" : "relative (Urel)")
        << nl
        << "    Omega(" << mesh_.time().value() << ") = "
        << omega() << " rad/s" << endl;

    // Frame velocity at the start time, and its old-time level (the frame is
    // taken as rotating steadily before the start)
    Uframe_.primitiveFieldRef() = frameVelocity(omega(), mesh_.C());
    Uframe_.oldTime();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::vector Foam::rotatingFrameModel::omega(const scalar t) const
{
    return axis_*omega_->value(t);
}


Foam::vector Foam::rotatingFrameModel::omega() const
{
    return omega(mesh_.time().value());
}


Foam::tmp<Foam::vectorField> Foam::rotatingFrameModel::velocity
(
    const vectorField& positions,
    const scalar t
) const
{
    return frameVelocity(omega(t), positions);
}


Foam::tmp<Foam::vectorField> Foam::rotatingFrameModel::velocity
(
    const vectorField& positions
) const
{
    return velocity(positions, mesh_.time().value());
}


Foam::scalar Foam::rotatingFrameModel::angle(const scalar t) const
{
    if (t == angleTime_)
    {
        return angle_;
    }

    // Composite Simpson from the cached time, sub-intervals of at most a
    // quarter time step (exact for constant and polynomial rates up to cubic)
    const scalar span = t - angleTime_;
    const scalar hMax = max(0.25*mesh_.time().deltaTValue(), SMALL);
    label n = max(label(2), label(std::ceil(mag(span)/hMax)));
    n += n % 2;
    const scalar h = span/n;

    scalar sum = omega_->value(angleTime_) + omega_->value(t);
    for (label i = 1; i < n; ++i)
    {
        sum += (i % 2 ? 4 : 2)*omega_->value(angleTime_ + i*h);
    }

    angle_ += sum*h/3;
    angleTime_ = t;

    return angle_;
}


Foam::vector Foam::rotatingFrameModel::toFrame
(
    const vector& v,
    const scalar t
) const
{
    // Rodrigues' rotation by -angle about axis_
    const scalar phi = -angle(t);
    const scalar c = std::cos(phi);
    const scalar s = std::sin(phi);

    return c*v + s*(axis_ ^ v) + (1 - c)*(axis_ & v)*axis_;
}


void Foam::rotatingFrameModel::correct()
{
    if (formulation_ == ABSOLUTE)
    {
        return;   // no Euler term, no frame velocity field to keep
    }

    // primitiveFieldRef() stores the old-time level once per time step
    Uframe_.primitiveFieldRef() = frameVelocity(omega(), mesh_.C());
}


Foam::tmp<Foam::volVectorField> Foam::rotatingFrameModel::U() const
{
    const dimensionedVector Omega("Omega", dimless/dimTime, omega());
    const dimensionedVector origin("origin", dimLength, origin_);

    // As SRF::SRFModel::U()
    return tmp<volVectorField>
    (
        new volVectorField
        (
            IOobject
            (
                "Usrf",
                mesh_.time().timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
            Omega
          ^ ((mesh_.C() - origin) - axis_*(axis_ & (mesh_.C() - origin)))
        )
    );
}


Foam::tmp<Foam::volVectorField::Internal> Foam::rotatingFrameModel::Su() const
{
    if (formulation_ == ABSOLUTE)
    {
        FatalErrorInFunction
            << "The relative formulation's frame terms were asked for with"
            << " 'formulation absolute'" << exit(FatalError);
    }

    const dimensionedVector Omega("Omega", dimless/dimTime, omega());
    const dimensionedVector origin("origin", dimLength, origin_);

    tmp<volVectorField::Internal> tSu
    (
        new volVectorField::Internal
        (
            IOobject
            (
                "rotatingFrameSu",
                mesh_.time().timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
            mesh_,
            dimensionedVector(dimVelocity/dimTime, Zero)
        )
    );
    volVectorField::Internal& Su = tSu.ref();

    // Same expressions, in the same order, as SRF::SRFModel::Su()
    if (coriolis_)
    {
        Su += 2.0*Omega ^ Urel_();
    }
    if (centrifugal_)
    {
        Su += Omega ^ (Omega ^ (mesh_.C()() - origin));
    }
    if (euler_)
    {
        // d(Omega x r)/dt with the scheme of ddt(Urel)
        tmp<fv::ddtScheme<vector>> ddtUrel
        (
            fv::ddtScheme<vector>::New
            (
                mesh_,
                mesh_.ddtScheme("ddt(" + Urel_.name() + ')')
            )
        );
        Su += ddtUrel.ref().fvcDdt(Uframe_)();
    }

    return tSu;
}


Foam::tmp<Foam::volVectorField> Foam::rotatingFrameModel::DDt
(
    const volVectorField& U
) const
{
    // As MRFZoneList::DDt + MRFZone::addCoriolis
    tmp<volVectorField> tacceleration
    (
        new volVectorField
        (
            IOobject
            (
                "rotatingFrame:acceleration",
                U.mesh().time().timeName(),
                U.mesh()
            ),
            U.mesh(),
            dimensionedVector(U.dimensions()/dimTime, Zero)
        )
    );
    vectorField& ddtUc = tacceleration.ref().primitiveFieldRef();
    const vectorField& Uc = U;
    const vector Omega = omega();

    forAll(ddtUc, celli)
    {
        ddtUc[celli] += (Omega ^ Uc[celli]);
    }

    return tacceleration;
}


void Foam::rotatingFrameModel::makeRelative(surfaceScalarField& phi) const
{
    // As MRFZone::makeRelativeRhoFlux (rho = 1)
    const surfaceVectorField& Cf = mesh_.Cf();
    const surfaceVectorField& Sf = mesh_.Sf();
    const vector Omega = omega();

    const vectorField& Cfi = Cf;
    const vectorField& Sfi = Sf;
    scalarField& phii = phi.primitiveFieldRef();

    forAll(phii, facei)
    {
        phii[facei] -= (Omega ^ (Cfi[facei] - origin_)) & Sfi[facei];
    }

    surfaceScalarField::Boundary& phibf = phi.boundaryFieldRef();
    forAll(phibf, patchi)
    {
        if (patchMotion_[patchi] == 1)
        {
            phibf[patchi] = 0.0;
        }
        else if (patchMotion_[patchi] == 2)
        {
            scalarField& pphi = phibf[patchi];
            const vectorField& pCf = Cf.boundaryField()[patchi];
            const vectorField& pSf = Sf.boundaryField()[patchi];
            forAll(pphi, i)
            {
                pphi[i] -= (Omega ^ (pCf[i] - origin_)) & pSf[i];
            }
        }
    }
}


Foam::tmp<Foam::scalarField> Foam::rotatingFrameModel::relative
(
    const tmp<scalarField>& tphi,
    const label patchi
) const
{
    // As MRFZoneList::relative + MRFZone::makeRelativeRhoFlux (one patch)
    tmp<scalarField> rphi(Foam::New(tphi, true));
    scalarField& pphi = rphi.ref();
    const vector Omega = omega();

    if (patchMotion_[patchi] == 1)
    {
        pphi = 0.0;
    }
    else if (patchMotion_[patchi] == 2)
    {
        const vectorField& pCf = mesh_.Cf().boundaryField()[patchi];
        const vectorField& pSf = mesh_.Sf().boundaryField()[patchi];
        forAll(pphi, i)
        {
            pphi[i] -= (Omega ^ (pCf[i] - origin_)) & pSf[i];
        }
    }
    tphi.clear();

    return rphi;
}


void Foam::rotatingFrameModel::correctBoundaryVelocity
(
    volVectorField& U
) const
{
    // As MRFZone::correctBoundaryVelocity: the patches turning with the
    // frame move at Omega(t) x r (r from the origin, as MRFZone)
    const vector Omega = omega();
    volVectorField::Boundary& Ubf = U.boundaryFieldRef();

    forAll(Ubf, patchi)
    {
        if (patchMotion_[patchi] == 1)
        {
            const vectorField& patchC = mesh_.Cf().boundaryField()[patchi];
            vectorField pfld(Ubf[patchi]);
            forAll(pfld, i)
            {
                pfld[i] = (Omega ^ (patchC[i] - origin_));
            }
            Ubf[patchi] == pfld;
        }
    }
}


bool Foam::rotatingFrameModel::read()
{
    if (regIOobject::read())
    {
        const formulationType before = formulation_;
        readCoeffs();
        if (formulation_ != before)
        {
            // The solver has created the fields of one formulation
            FatalIOErrorInFunction(*this)
                << "Entry 'formulation' in " << name()
                << " changed during the run; restart the solver"
                << exit(FatalIOError);
        }
        return true;
    }

    return false;
}


// ************************************************************************* //
