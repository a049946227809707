from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.error_body import ErrorBody
from ...models.simulate_reset import SimulateReset
from ...models.simulated_reset import SimulatedReset
from typing import cast



def _get_kwargs(
    *,
    body: SimulateReset,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/simulate/reset",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ErrorBody | SimulatedReset | None:
    if response.status_code == 200:
        response_200 = SimulatedReset.from_dict(response.json())



        return response_200

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if response.status_code == 422:
        response_422 = ErrorBody.from_dict(response.json())



        return response_422

    if response.status_code == 429:
        response_429 = ErrorBody.from_dict(response.json())



        return response_429

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ErrorBody | SimulatedReset]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateReset,

) -> Response[ErrorBody | SimulatedReset]:
    """ Draw the initial state of the world seeded `seed` (as a session's world with that seed
    starts) and an observation of it; nothing is stored.

    Args:
        body (SimulateReset): `POST /v1/simulate/reset`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | SimulatedReset]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateReset,

) -> ErrorBody | SimulatedReset | None:
    """ Draw the initial state of the world seeded `seed` (as a session's world with that seed
    starts) and an observation of it; nothing is stored.

    Args:
        body (SimulateReset): `POST /v1/simulate/reset`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | SimulatedReset
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateReset,

) -> Response[ErrorBody | SimulatedReset]:
    """ Draw the initial state of the world seeded `seed` (as a session's world with that seed
    starts) and an observation of it; nothing is stored.

    Args:
        body (SimulateReset): `POST /v1/simulate/reset`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | SimulatedReset]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateReset,

) -> ErrorBody | SimulatedReset | None:
    """ Draw the initial state of the world seeded `seed` (as a session's world with that seed
    starts) and an observation of it; nothing is stored.

    Args:
        body (SimulateReset): `POST /v1/simulate/reset`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | SimulatedReset
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
