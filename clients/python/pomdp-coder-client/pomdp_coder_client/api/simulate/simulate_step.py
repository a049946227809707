from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.error_body import ErrorBody
from ...models.simulate_step import SimulateStep
from ...models.simulated_step import SimulatedStep
from typing import cast



def _get_kwargs(
    *,
    body: SimulateStep,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/simulate/step",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ErrorBody | SimulatedStep | None:
    if response.status_code == 200:
        response_200 = SimulatedStep.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ErrorBody | SimulatedStep]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateStep,

) -> Response[ErrorBody | SimulatedStep]:
    """ Step `step` of the world seeded `seed` from the given state (what a session's world with
    that seed draws at that step): the next state, the observation, the reward, done; nothing is
    stored.

    Args:
        body (SimulateStep): `POST /v1/simulate/step`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | SimulatedStep]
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
    body: SimulateStep,

) -> ErrorBody | SimulatedStep | None:
    """ Step `step` of the world seeded `seed` from the given state (what a session's world with
    that seed draws at that step): the next state, the observation, the reward, done; nothing is
    stored.

    Args:
        body (SimulateStep): `POST /v1/simulate/step`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | SimulatedStep
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: SimulateStep,

) -> Response[ErrorBody | SimulatedStep]:
    """ Step `step` of the world seeded `seed` from the given state (what a session's world with
    that seed draws at that step): the next state, the observation, the reward, done; nothing is
    stored.

    Args:
        body (SimulateStep): `POST /v1/simulate/step`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | SimulatedStep]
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
    body: SimulateStep,

) -> ErrorBody | SimulatedStep | None:
    """ Step `step` of the world seeded `seed` from the given state (what a session's world with
    that seed draws at that step): the next state, the observation, the reward, done; nothing is
    stored.

    Args:
        body (SimulateStep): `POST /v1/simulate/step`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | SimulatedStep
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
