from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.episode_view import EpisodeView
from ...models.error_body import ErrorBody
from typing import cast



def _get_kwargs(
    id: str,
    index: int,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/datasets/{id}/episodes/{index}".format(id=quote(str(id), safe=""),index=quote(str(index), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> EpisodeView | ErrorBody | None:
    if response.status_code == 200:
        response_200 = EpisodeView.from_dict(response.json())



        return response_200

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[EpisodeView | ErrorBody]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> Response[EpisodeView | ErrorBody]:
    """ Episode `index` of a dataset, for reading it step by step (the console's dataset page).

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[EpisodeView | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
index=index,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> EpisodeView | ErrorBody | None:
    """ Episode `index` of a dataset, for reading it step by step (the console's dataset page).

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        EpisodeView | ErrorBody
     """


    return sync_detailed(
        id=id,
index=index,
client=client,

    ).parsed

async def asyncio_detailed(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> Response[EpisodeView | ErrorBody]:
    """ Episode `index` of a dataset, for reading it step by step (the console's dataset page).

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[EpisodeView | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
index=index,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> EpisodeView | ErrorBody | None:
    """ Episode `index` of a dataset, for reading it step by step (the console's dataset page).

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        EpisodeView | ErrorBody
     """


    return (await asyncio_detailed(
        id=id,
index=index,
client=client,

    )).parsed
