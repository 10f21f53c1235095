from sar_optical_stereo.core import errors


def test_message_and_hint_are_joined():
    err = errors.RpcError("The raster has no RPC.", "Attach one with sarstereo:attachrpc.")
    assert str(err) == "The raster has no RPC. Attach one with sarstereo:attachrpc."
    assert err.message == "The raster has no RPC."
    assert isinstance(err, errors.InputError)
    assert isinstance(err, errors.SarStereoError)


def test_without_hint():
    assert str(errors.ConvergenceError("Did not converge.")) == "Did not converge."


def test_cancelled_is_not_an_error():
    assert not issubclass(errors.Cancelled, errors.SarStereoError)
