from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.error_body import ErrorBody
from ...models.evidence_answer import EvidenceAnswer
from ...models.evidence_request import EvidenceRequest
from typing import cast



def _get_kwargs(
    *,
    body: EvidenceRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/programs/evidence",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ErrorBody | EvidenceAnswer | None:
    if response.status_code == 200:
        response_200 = EvidenceAnswer.from_dict(response.json())



        return response_200

    if response.status_code == 400:
        response_400 = ErrorBody.from_dict(response.json())



        return response_400

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if response.status_code == 422:
        response_422 = ErrorBody.from_dict(response.json())



        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ErrorBody | EvidenceAnswer]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: EvidenceRequest,

) -> Response[ErrorBody | EvidenceAnswer]:
    """ The exact evidence of a model set over episodes seen without their states: each episode's
    log p(observations, rewards, done | actions), each step's predictive probability, the first
    step the models cannot explain. The sources are read, validated, compiled and run in the
    sandbox as every program is; nothing is stored.

    Args:
        body (EvidenceRequest): `POST /v1/programs/evidence`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | EvidenceAnswer]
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
    body: EvidenceRequest,

) -> ErrorBody | EvidenceAnswer | None:
    """ The exact evidence of a model set over episodes seen without their states: each episode's
    log p(observations, rewards, done | actions), each step's predictive probability, the first
    step the models cannot explain. The sources are read, validated, compiled and run in the
    sandbox as every program is; nothing is stored.

    Args:
        body (EvidenceRequest): `POST /v1/programs/evidence`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | EvidenceAnswer
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: EvidenceRequest,

) -> Response[ErrorBody | EvidenceAnswer]:
    """ The exact evidence of a model set over episodes seen without their states: each episode's
    log p(observations, rewards, done | actions), each step's predictive probability, the first
    step the models cannot explain. The sources are read, validated, compiled and run in the
    sandbox as every program is; nothing is stored.

    Args:
        body (EvidenceRequest): `POST /v1/programs/evidence`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ErrorBody | EvidenceAnswer]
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
    body: EvidenceRequest,

) -> ErrorBody | EvidenceAnswer | None:
    """ The exact evidence of a model set over episodes seen without their states: each episode's
    log p(observations, rewards, done | actions), each step's predictive probability, the first
    step the models cannot explain. The sources are read, validated, compiled and run in the
    sandbox as every program is; nothing is stored.

    Args:
        body (EvidenceRequest): `POST /v1/programs/evidence`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ErrorBody | EvidenceAnswer
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
